<?xml version="1.0" encoding="UTF-8"?>
<!-- dual_learner: a robot learning run (plotjuggler -l config/plotjuggler_robot.xml). From the top: the path from odom (x against y); phi_G and phi_B; D_G and D_B; the command o_com and its parts -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="robot learning run" containers="1">
   <Container>
    <DockSplitter orientation="-" count="4" sizes="0.250000;0.250000;0.250000;0.250000">
      <DockArea name="...">
       <plot mode="XYPlot" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="path" curve_x="/robot/odom/pose/pose/position/x" curve_y="/robot/odom/pose/pose/position/y" color="#1f77b4"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/robot/sensing/phi_G/position" color="#1f77b4"/>
        <curve name="/robot/sensing/phi_B/position" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/robot/sensing/D_G/position" color="#1f77b4"/>
        <curve name="/robot/sensing/D_B/position" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/robot/command/o_com/position" color="#1f77b4"/>
        <curve name="/robot/o_ico/o_ico/position" color="#d62728"/>
        <curve name="/robot/o_rl/o_rl/position" color="#2ca02c"/>
       </plot>
      </DockArea>
    </DockSplitter>
   </Container>
  </Tab>
  <currentTabIndex index="0"/>
 </tabbed_widget>
 <use_relative_time_offset enabled="1"/>
 <Plugins>
  <plugin ID="ROS2 Topic Subscriber">
   <use_header_stamp value="false"/>
   <discard_large_arrays value="true"/>
   <max_array_size value="500"/>
  </plugin>
 </Plugins>
 <previouslyLoaded_Streamer name="ROS2 Topic Subscriber"/>
</root>
