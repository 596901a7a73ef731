<!-- Evaluation through ROS: the simulator, dr_strategy serving a run, and eval_goals, which runs
     the world's goal set through the reach_goal_image action (ground truth from the simulator's
     observations) and prints the success table. Ends when the table is printed. -->
<launch>
  <arg name="world" default="four_rooms"/>
  <arg name="run" doc="run directory with config.yaml and checkpoint.pt"/>
  <arg name="preset" default="" doc="unused: the camera size is the run's (kept for older command lines)"/>
  <arg name="image_size" default="0" doc="camera size (0: world_model.image_size of the config the run uses, from drs config): RUN/config.yaml's"/>
  <arg name="trials" default="0" doc="trials per goal (0: the world's)"/>
  <arg name="max_steps" default="0" doc="steps per trial (0: the world's limit)"/>
  <arg name="starts" default="world" doc="world: the world's start; near:R: R units from each goal, achiever only"/>
  <arg name="threads" default="0"/>
  <arg name="set" default="" doc="space-separated agent.* overrides of how the run acts (serve.launch's set)"/>
  <arg name="out" default="$(arg run)/eval_ros"/>
  <arg name="rviz" default="false"/>
  <include file="$(find dr_strategy)/launch/serve.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="run" value="$(arg run)"/>
    <arg name="image_size" value="$(arg image_size)"/>
    <arg name="threads" value="$(arg threads)"/>
    <arg name="set" value="$(arg set)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="required" value="false"/>
  </include>
  <!-- Not required: eval_goals ends the others and the launch when it is done or fails. -->
  <node pkg="dr_strategy" type="eval_goals" name="eval_goals" output="screen">
    <param name="out" value="$(arg out)"/>
    <param name="trials" value="$(arg trials)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="starts" value="$(arg starts)"/>
    <param name="shutdown_when_done" value="$(eval 'simulator dr_strategy' + (' rviz' if arg('rviz') else ''))"/>
    <param name="end_launch" value="true"/>
  </node>
</launch>
