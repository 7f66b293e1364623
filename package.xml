<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Elastica Workbench</name>
  <description>Fair planar curves by Euler elastica: fit a continuous or discrete elastica to sketch edges, B-splines, Béziers, lines, arcs and planar edges, as a sketch or a parametric feature with curvature comb.</description>
  <version>0.1.0</version>
  <date>2026-12-14</date>
  <maintainer email="maintainers@users.noreply.elasticaworkbench.example">Elastica Workbench maintainers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <url type="repository" branch="main">https://github.com/freecad-elastica/freecad_elastica</url>
  <url type="bugtracker">https://github.com/freecad-elastica/freecad_elastica/issues</url>
  <icon>resources/icons/ElasticaWorkbench.svg</icon>
  <tag>curves</tag>
  <tag>fairing</tag>
  <tag>elastica</tag>
  <tag>sketch</tag>
  <content>
    <workbench>
      <name>Elastica</name>
      <classname>ElasticaWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/ElasticaWorkbench.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <depend type="python">numpy</depend>
      <depend type="python">scipy</depend>
      <depend type="python">nlopt</depend>
    </workbench>
  </content>
</package>
