<?xml version="1.0"?>
<!-- An empty stand-in for ROS's media_export package, which Debian does not ship: rviz asks
     rospack for it at start ("no such package media_export") to find extra Ogre media, and
     there is none to find. rviz.launch puts this folder on rviz's ROS_PACKAGE_PATH. -->
<package format="2">
  <name>media_export</name>
  <version>0.0.0</version>
  <description>Empty stand-in for media_export (nothing exported), for rviz on Debian.</description>
  <maintainer email="dev@dr-strategy.invalid">dr_strategy developers</maintainer>
  <license>MIT</license>
</package>
