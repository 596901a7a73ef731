<!-- A training session: the simulator and the dr_strategy node in train mode (explores with
     strategic dreaming against ~step, learns in-process, publishes `experience`). Ends when the
     frame budget is done: dr_strategy then shuts the other nodes down, so every process
     finishes cleanly (the run directory keeps the checkpoint; rerun to resume). Ctrl-C saves a
     checkpoint first. -->
<launch>
  <arg name="world" default="four_rooms" doc="world name (worlds/NAME.yaml) or path"/>
  <arg name="preset" default="cpu" doc="tiny | cpu | paper, or a preset file"/>
  <arg name="agent" default="drstrategy" doc="drstrategy | lexa | lexa_explore | no_strategic_explore | no_strategic_achieve | no_focused"/>
  <arg name="frames" default="100000" doc="total environment frames of the run (the cpu preset acts randomly for its first 50,000)"/>
  <arg name="seed" default="0"/>
  <arg name="threads" default="0" doc="torch threads (0: the preset's)"/>
  <arg name="set" default="" doc="space-separated preset overrides a.b=value"/>
  <arg name="run" default="$(env HOME)/.ros/dr_strategy/runs/$(arg world)_$(arg agent)_$(arg preset)_s$(arg seed)" doc="run directory"/>
  <arg name="image_size" default="0" doc="camera size (0: world_model.image_size of the config the run uses, from drs config): the stored one when resuming RUN, else the preset's"/>
  <arg name="record" default="false" doc="rosbag record the experience topic to the bag arg"/>
  <arg name="bag" default="$(arg run)/experience.bag"/>
  <arg name="bag_dir" default="$(eval arg('bag').rsplit('/', 1)[0])"/>
  <arg name="wait_for_subscribers" default="$(eval 1 if arg('record') else 0)" doc="wait (up to 30 s) for this many experience subscribers before the first frame: 1 for a separately started rosbag record"/>
  <arg name="rviz" default="false"/>

  <!-- Not required: dr_strategy shuts the others down when it is done or fails. -->
  <node pkg="dr_strategy" type="simulator" name="simulator" output="log">
    <param name="world" value="$(arg world)"/>
    <!-- The camera size is the model's: world_model.image_size of the config the run uses, printed
         by the built drs tool ($(find dr_strategy)/drs resolves to it), unless image_size:=N. -->
    <param if="$(eval arg('image_size') != 0)" name="image_size" value="$(arg image_size)"/>
    <param unless="$(eval arg('image_size') != 0)" name="image_size" type="int"
           command="$(find dr_strategy)/drs config --run $(arg run) --preset $(arg preset) --sets '$(arg set)' --get world_model.image_size"/>
    <param name="seed" value="$(arg seed)"/>
  </node>
  <node pkg="dr_strategy" type="dr_strategy" name="dr_strategy" output="screen">
    <param name="mode" value="train"/>
    <param name="run" value="$(arg run)"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="agent" value="$(arg agent)"/>
    <param name="frames" value="$(arg frames)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="set" value="$(arg set)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    <param name="shutdown_when_done" value="$(eval 'simulator record_experience' + (' rviz' if arg('rviz') else ''))"/>
    <param name="end_launch" value="true"/>
  </node>
  <node if="$(arg record)" pkg="rosbag" type="record" name="record_experience" output="log"
        args="-O $(arg bag) experience"
        launch-prefix="bash -c 'mkdir -p $(arg bag_dir) &amp;&amp; exec &quot;$0&quot; &quot;$@&quot;'"/>
  <include if="$(arg rviz)" file="$(find dr_strategy)/launch/rviz.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
</launch>
