<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.uavmapfusion</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>UAV-MapFusion</name>
  <summary>Merge multi-session UAV LiDAR flights into one georeferenced map</summary>
  <description>
    <p>UAV-MapFusion aligns several UAV LiDAR flight sessions with loop closures and
      time-aligned RTK, optimises them coarse-to-fine and exports LAS 1.4 and PLY maps.</p>
  </description>
  <launchable type="desktop-id">uav-mapfusion.desktop</launchable>
  <provides>
    <binary>uav-mapfusion</binary>
    <binary>uav-mapfusion-cli</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Geography</category>
  </categories>
</component>
