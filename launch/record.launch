<launch>
  <!-- Topics are relative: inside a namespace the bag holds that fish's topics.
       Records what scripts/analyze needs (and the controller's topics) to
       $(arg dir)/<task>_seed<seed>_<date-time>.bag (rosbag record -o adds the time). -->
  <arg name="task" default="task1" doc="task name, first part of the bag's name"/>
  <arg name="seed" default="0" doc="seed, second part of the bag's name"/>
  <arg name="dir" default="$(env HOME)/.ros/bags" doc="folder of the bag (created if missing)"/>
  <arg name="extra_topics" default="" doc="more topics, space separated"/>

  <!-- Refuses an argument this file does not declare (roslaunch would ignore it) while roslaunch
       reads this file, before any node starts: launch_check ($(find) followed by a name resolves
       to the package's executable, as xacro's command does). -->
  <param name="launch_check/record" command="$(find asc_fish)/launch_check --launch-file $(dirname)/record.launch"/>
  <node pkg="rosbag" type="record" name="record_$(arg task)_$(arg seed)" output="screen" required="true"
        launch-prefix="bash -c 'mkdir -p $(arg dir) &amp;&amp; $0 $@'"
        args="-o $(arg dir)/$(arg task)_seed$(arg seed)
              fish/odom fish/joint_states fish/energy fish/target fish/cpg_command fish/compensation
              fish/servo_command trainer/status /tf /tf_static /clock $(arg extra_topics)"/>
</launch>
