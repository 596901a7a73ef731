<!-- Serve a trained agent: the simulator and the dr_strategy node in serve mode
     (reach_goal_image service and action). Reloads checkpoints announced on `checkpoint`. -->
<launch>
  <arg name="world" default="four_rooms"/>
  <arg name="run" doc="run directory with config.yaml and checkpoint.pt"/>
  <arg name="preset" default="" doc="unused: the camera size is the run's (kept for older command lines)"/>
  <arg name="image_size" default="0" doc="camera size (0: world_model.image_size of the config the run uses, from drs config): RUN/config.yaml's"/>
  <arg name="threads" default="0"/>
  <arg name="set" default="" doc="space-separated agent.* overrides of how the run acts, e.g. agent.achiever.planner=gradient"/>
  <arg name="max_steps" default="0" doc="default goal step limit (0: the world's)"/>
  <arg name="reach_distance" default="0.1" doc="'reached' below this predicted temporal distance"/>
  <arg name="simulator" default="true" doc="start the simulator too"/>
  <arg name="rviz" default="false"/>
  <arg name="required" default="true" doc="the launch ends if the simulator or dr_strategy dies (eval.launch: false; eval_goals ends them)"/>

  <node if="$(arg simulator)" pkg="dr_strategy" type="simulator" name="simulator" output="log" required="$(arg required)">
    <param name="world" value="$(arg world)"/>
    <!-- The camera size is the model's: world_model.image_size of the config the run uses, printed
         by the built drs tool ($(find dr_strategy)/drs resolves to it), unless image_size:=N. -->
    <param if="$(eval arg('image_size') != 0)" name="image_size" value="$(arg image_size)"/>
    <param unless="$(eval arg('image_size') != 0)" name="image_size" type="int"
           command="$(find dr_strategy)/drs config --run $(arg run) --get world_model.image_size"/>
  </node>
  <node pkg="dr_strategy" type="dr_strategy" name="dr_strategy" output="screen" required="$(arg required)">
    <param name="mode" value="serve"/>
    <param name="run" value="$(arg run)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="set" value="$(arg set)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="reach_distance" value="$(arg reach_distance)"/>
  </node>
  <include if="$(arg rviz)" file="$(find dr_strategy)/launch/rviz.launch">
    <arg name="world" value="$(arg world)"/>
  </include>
</launch>
