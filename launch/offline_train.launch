<!-- Offline training from bags of dr_strategy/Experience (and/or the live topic): world model,
     landmarks and every policy; atomic checkpoints announced on `checkpoint`. -->
<launch>
  <arg name="bags" default="" doc="space-separated bag files (none: live:=true learns from the live topic alone)"/>
  <arg name="out" doc="run directory (resumed if it holds config.yaml and checkpoint.pt)"/>
  <arg name="preset" default="cpu"/>
  <arg name="agent" default="drstrategy"/>
  <arg name="seed" default="0"/>
  <arg name="threads" default="0"/>
  <arg name="updates" default="0" doc="updates (0: bag frames / train_every, the paper's ratio)"/>
  <arg name="checkpoint_every" default="200" doc="updates between checkpoints"/>
  <arg name="live" default="false" doc="also learn from the live experience topic (then runs until shutdown)"/>
  <arg name="set" default=""/>
  <node pkg="dr_strategy" type="trainer" name="trainer" output="screen" required="true">
    <param name="bags" value="$(arg bags)"/>
    <param name="out" value="$(arg out)"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="agent" value="$(arg agent)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="updates" value="$(arg updates)"/>
    <param name="checkpoint_every" value="$(arg checkpoint_every)"/>
    <param name="live" value="$(arg live)"/>
    <param name="set" value="$(arg set)"/>
  </node>
</launch>
