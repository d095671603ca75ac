<?xml version="1.0" encoding="UTF-8"?>
<!-- dual_learner: a cart-pole learning run (plotjuggler -l config/plotjuggler_cartpole.xml). From the top: each trial's steps; ICO's rho_1..4 and the actor's w_1..4 after each trial (x, x_dot, theta, theta_dot); theta and x; the command o_com and its parts o_ico and o_rl -->
<root>
 <tabbed_widget name="Main Window" parent="main_window">
  <Tab tab_name="cart-pole learning run" containers="1">
   <Container>
    <DockSplitter orientation="-" count="5" sizes="0.200000;0.200000;0.200000;0.200000;0.200000">
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/cartpole/trial_stats/data[1]" color="#1f77b4"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/cartpole/ico_weights/rho_1/position" color="#1f77b4"/>
        <curve name="/cartpole/ico_weights/rho_2/position" color="#d62728"/>
        <curve name="/cartpole/ico_weights/rho_3/position" color="#2ca02c"/>
        <curve name="/cartpole/ico_weights/rho_4/position" color="#ff7f0e"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/cartpole/rl_weights/w_1/position" color="#1f77b4"/>
        <curve name="/cartpole/rl_weights/w_2/position" color="#d62728"/>
        <curve name="/cartpole/rl_weights/w_3/position" color="#2ca02c"/>
        <curve name="/cartpole/rl_weights/w_4/position" color="#ff7f0e"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/cartpole/joint_states/pole/position" color="#1f77b4"/>
        <curve name="/cartpole/joint_states/cart/position" color="#d62728"/>
       </plot>
      </DockArea>
      <DockArea name="...">
       <plot mode="TimeSeries" style="Lines" flip_x="false" flip_y="false">
        <range left="0" right="1" top="1" bottom="0"/>
        <limitY/>
        <curve name="/cartpole/command/o_com/position" color="#1f77b4"/>
        <curve name="/cartpole/o_ico/o_ico/position" color="#d62728"/>
        <curve name="/cartpole/o_rl/o_rl/position" color="#2ca02c"/>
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
