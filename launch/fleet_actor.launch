<!-- Actors index..last of fleet.launch (it passes every argument): one simulator + dr_strategy
     pair in namespace actorINDEX, then the rest by including this file again. Each actor's tf
     frames hang from the shared map as actorINDEX/odom -> actorINDEX/base_link. -->
<launch>
  <arg name="index"/>
  <arg name="last"/>
  <arg name="world"/>
  <arg name="preset"/>
  <arg name="agent"/>
  <arg name="run"/>
  <arg name="frames"/>
  <arg name="seed"/>
  <arg name="threads"/>
  <arg name="set"/>
  <arg name="image_size"/>

  <group ns="actor$(arg index)">
    <!-- The trainer's topics are the fleet's, outside the actors' namespaces. -->
    <remap from="experience" to="/experience"/>
    <remap from="checkpoint" to="/checkpoint"/>
    <node pkg="dr_strategy" type="simulator" name="simulator" output="log">
      <param name="world" value="$(arg world)"/>
      <!-- The camera size is the model's: world_model.image_size of the config the run uses, printed
           by the built drs tool ($(find dr_strategy)/drs resolves to it), unless image_size:=N. -->
      <param if="$(eval arg('image_size') != 0)" name="image_size" value="$(arg image_size)"/>
      <param unless="$(eval arg('image_size') != 0)" name="image_size" type="int"
             command="$(find dr_strategy)/drs config --run $(arg run)/actor$(arg index) --preset $(arg preset) --sets '$(arg set)' --get world_model.image_size"/>
      <param name="seed" value="$(eval arg('seed') + arg('index'))"/>
      <param name="publish_clock" value="false"/>
      <param name="odom_frame" value="actor$(arg index)/odom"/>
      <param name="base_frame" value="actor$(arg index)/base_link"/>
      <param name="camera_frame" value="actor$(arg index)/camera_optical"/>
    </node>
    <node pkg="dr_strategy" type="dr_strategy" name="dr_strategy" output="screen">
      <param name="mode" value="train"/>
      <param name="learn" value="false"/>
      <param name="run" value="$(arg run)/actor$(arg index)"/>
      <param name="preset" value="$(arg preset)"/>
      <param name="agent" value="$(arg agent)"/>
      <param name="frames" value="$(arg frames)"/>
      <param name="seed" value="$(eval arg('seed') + arg('index'))"/>
      <param name="threads" value="$(arg threads)"/>
      <param name="set" value="$(arg set)"/>
      <param name="wait_for_subscribers" value="1"/>
      <param name="shutdown_when_done" value="simulator"/>
    </node>
  </group>
  <include if="$(eval arg('index') &lt; arg('last'))" file="$(find dr_strategy)/launch/fleet_actor.launch">
    <arg name="index" value="$(eval arg('index') + 1)"/>
    <arg name="last" value="$(arg last)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="preset" value="$(arg preset)"/>
    <arg name="agent" value="$(arg agent)"/>
    <arg name="run" value="$(arg run)"/>
    <arg name="frames" value="$(arg frames)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="threads" value="$(arg threads)"/>
    <arg name="set" value="$(arg set)"/>
    <arg name="image_size" value="$(arg image_size)"/>
  </include>
</launch>
