<!-- Many actors, one learner: `actors` simulator + dr_strategy pairs, each in its own namespace
     (actorFIRST, actorFIRST+1, ...), act with the agent's strategy (train mode with ~learn false:
     seed frames, then curious landmark -> highway -> explorer) and publish their experience on
     /experience; one trainer learns from all of them (one replay stream per actor) and announces
     its checkpoints on /checkpoint, which every actor loads at its next episode start. Runs until
     Ctrl-C (every node checkpoints first) or until the actors' frames are done (the trainer then
     waits for more). Actors on other hosts: the same file with trainer:=false and another
     `first` (README, "Many actors, one trainer"). -->
<launch>
  <arg name="actors" default="2" doc="simulator + dr_strategy pairs started here"/>
  <arg name="world" default="four_rooms" doc="world name (worlds/NAME.yaml) or path"/>
  <arg name="preset" default="cpu" doc="tiny | cpu | paper, or a preset file (the same for the trainer and every actor)"/>
  <arg name="agent" default="drstrategy"/>
  <arg name="run" default="$(env HOME)/.ros/dr_strategy/fleets/$(arg world)_$(arg agent)_$(arg preset)" doc="fleet directory: RUN/trainer (the learner's run), RUN/actorI (each actor's)"/>
  <arg name="frames" default="1000000" doc="frames of each actor; done, it stops with its simulator"/>
  <arg name="seed" default="0" doc="the trainer's seed; actor I acts with seed + I"/>
  <arg name="first" default="0" doc="index of the first actor started here (other hosts: after those of the first)"/>
  <arg name="trainer" default="true" doc="start the trainer here (one per fleet)"/>
  <arg name="threads" default="0" doc="the trainer's torch threads (0: the preset's)"/>
  <arg name="actor_threads" default="1" doc="each actor's torch threads"/>
  <arg name="checkpoint_every" default="200" doc="trainer updates between checkpoints (also every checkpoint_seconds)"/>
  <arg name="set" default="" doc="space-separated preset overrides a.b=value (trainer and actors)"/>
  <arg name="image_size" default="0" doc="camera size (0: world_model.image_size of the config the run uses, from drs config): each actor's, the stored one when resuming RUN/actorI, else the preset's"/>

  <node if="$(arg trainer)" pkg="dr_strategy" type="trainer" name="trainer" output="screen" required="true">
    <param name="live" value="true"/>
    <param name="out" value="$(arg run)/trainer"/>
    <param name="preset" value="$(arg preset)"/>
    <param name="agent" value="$(arg agent)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="checkpoint_every" value="$(arg checkpoint_every)"/>
    <param name="set" value="$(arg set)"/>
  </node>
  <include if="$(eval arg('actors') > 0)" file="$(find dr_strategy)/launch/fleet_actor.launch">
    <arg name="index" value="$(arg first)"/>
    <arg name="last" value="$(eval arg('first') + arg('actors') - 1)"/>
    <arg name="world" value="$(arg world)"/>
    <arg name="preset" value="$(arg preset)"/>
    <arg name="agent" value="$(arg agent)"/>
    <arg name="run" value="$(arg run)"/>
    <arg name="frames" value="$(arg frames)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="threads" value="$(arg actor_threads)"/>
    <arg name="set" value="$(arg set)"/>
    <arg name="image_size" value="$(arg image_size)"/>
  </include>
</launch>
