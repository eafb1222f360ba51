<?xml version="1.0"?>
<package format="2">
  <name>lr_test_meshes</name>
  <version>0.0.1</version>
  <description>Meshes for the loader tests (found through ROS_PACKAGE_PATH by this name).</description>
  <maintainer email="dev@example.org">lightrocks</maintainer>
  <license>BSD-3-Clause</license>
</package>
