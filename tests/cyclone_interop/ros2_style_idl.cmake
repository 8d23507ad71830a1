# SPDX-License-Identifier: Apache-2.0
# cmake -DIN=<our idl> -DOUT=<file> -P ros2_style_idl.cmake
# Rewrites one of our IDL files into the layout rosidl generates for DDS vendors:
# module pkg { module msg { module dds_ { struct Type_ { ... }; }; }; };
# so that a Cyclone DDS peer registers the very type names ROS 2 nodes use.
file(READ ${IN} text)
string(REGEX REPLACE "([a-z_0-9]+)::msg::([A-Za-z0-9]+)" "\\1::msg::dds_::\\2_" text "${text}")
string(REGEX REPLACE "module msg \\{" "module msg { module dds_ {" text "${text}")
string(REGEX REPLACE "struct ([A-Za-z0-9]+) \\{" "struct \\1_ {" text "${text}")
string(REGEX REPLACE "\\}; \\};\n" "}; }; };\n" text "${text}")
file(WRITE ${OUT} "${text}")
