<!-- The pptrack_ros node on a live cloud topic, and RViz with pptrack's view (issue 20).
     ROS_PACKAGE_PATH=build/ros roslaunch pptrack pptrack.launch [cloud_topic:=...] [map:=true]
     Depth images instead of clouds: depth_topic:=/camera/depth_registered/image_raw (its
     camera_info beside it, or camera_info_topic:=...) [color_topic:=/camera/rgb/image_raw]
     Every other setting as a private parameter of the node, named as `pptrack config dump` names
     it with '_' for '-' (e.g. <param name="voxel" value="0.06"/>), or a YAML file: config:=F -->
<launch>
  <arg name="cloud_topic" default="/camera/depth_registered/points"/>
  <arg name="depth_topic" default=""/>
  <arg name="camera_info_topic" default=""/>
  <arg name="color_topic" default=""/>
  <arg name="world_frame" default="odom"/>
  <arg name="map" default="false"/>
  <arg name="drive" default="false"/>
  <arg name="config" default=""/>
  <arg name="rviz" default="true"/>
  <node pkg="pptrack" type="pptrack_ros" name="pptrack" output="screen" required="true">
    <param name="cloud_topic" value="$(arg cloud_topic)"/>
    <param name="depth_topic" value="$(arg depth_topic)"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <param name="color_topic" value="$(arg color_topic)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="map" value="$(arg map)"/>
    <param name="drive" value="$(arg drive)"/>
    <param name="config" value="$(arg config)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find pptrack)/launch/pptrack.rviz"/>
</launch>
