<!--
  A Unitree B1-like quadruped with a Unitree Z1-like 6-DoF arm on its back and
  the depth camera at the arm's end effector (public specifications, DESIGN.md).

  Whole-body control sees the trunk as a planar holonomic base (slide x, slide
  y, hinge yaw, velocity actuators), as the robot's own locomotion controller
  makes it on the real robot. The trunk's gait motion (height, roll, pitch)
  is on three more joints below the planar base (trunk_z, trunk_roll,
  trunk_pitch, position actuators) and the legs follow a trot pattern: focusnbv
  drives both from the gait phase; the controller does not know about them.

  Zero pose: standing, arm folded (Z1 zero: upper arm back, forearm forward).
  Robot geoms are in group 2 (not rendered into depth) and collide with
  obstacles only (contype 2 / conaffinity 1).
-->
<mujoco model="legged_manipulator">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="lm">
      <geom group="2" contype="2" conaffinity="1" rgba="0.25 0.25 0.28 1" density="500"/>
      <joint damping="0" armature="0.05"/>
      <default class="leg">
        <geom type="capsule" size="0.035" rgba="0.2 0.2 0.22 1"/>
        <joint armature="0.02"/>
      </default>
      <default class="z1">
        <geom rgba="0.85 0.85 0.88 1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="base_link" pos="0 0 0" childclass="lm" gravcomp="1">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
      <site name="base_center" pos="0 0 0.5" size="0.01" group="5"/>
      <body name="trunk" pos="0 0 0.5" gravcomp="1">
        <joint name="trunk_z" type="slide" axis="0 0 1" range="-0.1 0.1"/>
        <joint name="trunk_roll" type="hinge" axis="1 0 0" range="-0.3 0.3"/>
        <joint name="trunk_pitch" type="hinge" axis="0 1 0" range="-0.3 0.3"/>
        <inertial pos="0 0 0" mass="50" diaginertia="0.5 2.0 2.2"/>
        <geom name="trunk_body" type="box" size="0.3235 0.15 0.075"/>
        <geom name="head" type="box" size="0.04 0.1 0.05" pos="0.34 0 0.01"/>
        <site name="sphere_front" pos="0.25 0 0" size="0.01" group="5"/>
        <site name="sphere_middle" pos="0 0 0" size="0.01" group="5"/>
        <site name="sphere_rear" pos="-0.25 0 0" size="0.01" group="5"/>
        <!-- the knees of the rear legs stick out 0.3 m behind their hips -->
        <site name="sphere_rear_knees" pos="-0.48 0 -0.2" size="0.01" group="5"/>
        <!-- legs: hip (abduction, x), thigh (y), calf (y); thigh and calf 0.35 m -->
        <body name="FL_hip" pos="0.3 0.12 0" childclass="leg" gravcomp="1">
          <joint name="FL_hip_joint" axis="1 0 0" range="-0.75 0.75"/>
          <geom name="FL_hip_geom" type="cylinder" size="0.05 0.04" euler="1.5708 0 0"/>
          <body name="FL_thigh" pos="0 0.09 0" gravcomp="1">
            <joint name="FL_thigh_joint" axis="0 1 0" range="-1.0 3.5"/>
            <geom name="FL_thigh_geom" fromto="0 0 0 0 0 -0.35"/>
            <body name="FL_calf" pos="0 0 -0.35" gravcomp="1">
              <joint name="FL_calf_joint" axis="0 1 0" range="-2.6 -0.6"/>
              <geom name="FL_calf_geom" fromto="0 0 0 0 0 -0.35" size="0.025"/>
              <geom name="FL_foot" type="sphere" size="0.04" pos="0 0 -0.35"/>
            </body>
          </body>
        </body>
        <body name="FR_hip" pos="0.3 -0.12 0" childclass="leg" gravcomp="1">
          <joint name="FR_hip_joint" axis="1 0 0" range="-0.75 0.75"/>
          <geom name="FR_hip_geom" type="cylinder" size="0.05 0.04" euler="1.5708 0 0"/>
          <body name="FR_thigh" pos="0 -0.09 0" gravcomp="1">
            <joint name="FR_thigh_joint" axis="0 1 0" range="-1.0 3.5"/>
            <geom name="FR_thigh_geom" fromto="0 0 0 0 0 -0.35"/>
            <body name="FR_calf" pos="0 0 -0.35" gravcomp="1">
              <joint name="FR_calf_joint" axis="0 1 0" range="-2.6 -0.6"/>
              <geom name="FR_calf_geom" fromto="0 0 0 0 0 -0.35" size="0.025"/>
              <geom name="FR_foot" type="sphere" size="0.04" pos="0 0 -0.35"/>
            </body>
          </body>
        </body>
        <body name="RL_hip" pos="-0.3 0.12 0" childclass="leg" gravcomp="1">
          <joint name="RL_hip_joint" axis="1 0 0" range="-0.75 0.75"/>
          <geom name="RL_hip_geom" type="cylinder" size="0.05 0.04" euler="1.5708 0 0"/>
          <body name="RL_thigh" pos="0 0.09 0" gravcomp="1">
            <joint name="RL_thigh_joint" axis="0 1 0" range="-1.0 3.5"/>
            <geom name="RL_thigh_geom" fromto="0 0 0 0 0 -0.35"/>
            <body name="RL_calf" pos="0 0 -0.35" gravcomp="1">
              <joint name="RL_calf_joint" axis="0 1 0" range="-2.6 -0.6"/>
              <geom name="RL_calf_geom" fromto="0 0 0 0 0 -0.35" size="0.025"/>
              <geom name="RL_foot" type="sphere" size="0.04" pos="0 0 -0.35"/>
            </body>
          </body>
        </body>
        <body name="RR_hip" pos="-0.3 -0.12 0" childclass="leg" gravcomp="1">
          <joint name="RR_hip_joint" axis="1 0 0" range="-0.75 0.75"/>
          <geom name="RR_hip_geom" type="cylinder" size="0.05 0.04" euler="1.5708 0 0"/>
          <body name="RR_thigh" pos="0 -0.09 0" gravcomp="1">
            <joint name="RR_thigh_joint" axis="0 1 0" range="-1.0 3.5"/>
            <geom name="RR_thigh_geom" fromto="0 0 0 0 0 -0.35"/>
            <body name="RR_calf" pos="0 0 -0.35" gravcomp="1">
              <joint name="RR_calf_joint" axis="0 1 0" range="-2.6 -0.6"/>
              <geom name="RR_calf_geom" fromto="0 0 0 0 0 -0.35" size="0.025"/>
              <geom name="RR_foot" type="sphere" size="0.04" pos="0 0 -0.35"/>
            </body>
          </body>
        </body>
        <!-- Z1-like arm on the back -->
        <body name="z1_link00" pos="0.1 0 0.075" childclass="z1" gravcomp="1">
          <geom name="z1_base_geom" type="cylinder" size="0.045 0.03" pos="0 0 0.03"/>
          <body name="z1_link01" pos="0 0 0.0585" gravcomp="1">
            <joint name="z1_joint1" axis="0 0 1" range="-2.618 2.618"/>
            <geom name="z1_link01_geom" type="cylinder" size="0.04 0.025" pos="0 0 0.02"/>
            <body name="z1_link02" pos="0 0 0.045" gravcomp="1">
              <joint name="z1_joint2" axis="0 1 0" range="0 2.967"/>
              <geom name="z1_link02_geom" type="capsule" fromto="0 0 0 -0.35 0 0" size="0.03"/>
              <body name="z1_link03" pos="-0.35 0 0" gravcomp="1">
                <joint name="z1_joint3" axis="0 1 0" range="-2.880 0"/>
                <geom name="z1_link03_geom" type="capsule" fromto="0 0 0 0.218 0 0.057" size="0.025"/>
                <site name="forearm_center" pos="0.109 0 0.0285" size="0.01" group="5"/>
                <body name="z1_link04" pos="0.218 0 0.057" gravcomp="1">
                  <joint name="z1_joint4" axis="0 1 0" range="-1.518 1.518"/>
                  <geom name="z1_link04_geom" type="capsule" fromto="0 0 0 0.07 0 0" size="0.025"/>
                  <body name="z1_link05" pos="0.07 0 0" gravcomp="1">
                    <joint name="z1_joint5" axis="0 0 1" range="-1.344 1.344"/>
                    <geom name="z1_link05_geom" type="cylinder" size="0.025 0.02"/>
                    <body name="z1_link06" pos="0.0492 0 0" gravcomp="1">
                      <joint name="z1_joint6" axis="1 0 0" range="-2.793 2.793"/>
                      <geom name="z1_link06_geom" type="cylinder" size="0.03 0.015" euler="0 1.5708 0"/>
                      <body name="end_effector" pos="0.06 0 0" gravcomp="1">
                        <geom name="camera_housing" type="box" size="0.012 0.04 0.02" pos="-0.012 0 0" rgba="0.15 0.15 0.15 1"/>
                        <site name="camera_site" pos="0 0 0" size="0.01" group="5"/>
                        <!-- looks along the link's +x, image up = the link's +z -->
                        <camera name="depth_camera" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="60"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="base_x_vel" joint="base_x" kv="5000" ctrlrange="-1 1"/>
    <velocity name="base_y_vel" joint="base_y" kv="5000" ctrlrange="-1 1"/>
    <velocity name="base_yaw_vel" joint="base_yaw" kv="2000" ctrlrange="-1 1"/>
    <position name="trunk_z_pos" joint="trunk_z" kp="20000" kv="1000"/>
    <position name="trunk_roll_pos" joint="trunk_roll" kp="5000" kv="200"/>
    <position name="trunk_pitch_pos" joint="trunk_pitch" kp="8000" kv="400"/>
    <position name="FL_hip_pos" joint="FL_hip_joint" kp="300" kv="10"/>
    <position name="FL_thigh_pos" joint="FL_thigh_joint" kp="300" kv="10"/>
    <position name="FL_calf_pos" joint="FL_calf_joint" kp="300" kv="10"/>
    <position name="FR_hip_pos" joint="FR_hip_joint" kp="300" kv="10"/>
    <position name="FR_thigh_pos" joint="FR_thigh_joint" kp="300" kv="10"/>
    <position name="FR_calf_pos" joint="FR_calf_joint" kp="300" kv="10"/>
    <position name="RL_hip_pos" joint="RL_hip_joint" kp="300" kv="10"/>
    <position name="RL_thigh_pos" joint="RL_thigh_joint" kp="300" kv="10"/>
    <position name="RL_calf_pos" joint="RL_calf_joint" kp="300" kv="10"/>
    <position name="RR_hip_pos" joint="RR_hip_joint" kp="300" kv="10"/>
    <position name="RR_thigh_pos" joint="RR_thigh_joint" kp="300" kv="10"/>
    <position name="RR_calf_pos" joint="RR_calf_joint" kp="300" kv="10"/>
    <velocity name="z1_joint1_vel" joint="z1_joint1" kv="100" ctrlrange="-1 1"/>
    <velocity name="z1_joint2_vel" joint="z1_joint2" kv="100" ctrlrange="-1 1"/>
    <velocity name="z1_joint3_vel" joint="z1_joint3" kv="100" ctrlrange="-1 1"/>
    <velocity name="z1_joint4_vel" joint="z1_joint4" kv="100" ctrlrange="-1 1"/>
    <velocity name="z1_joint5_vel" joint="z1_joint5" kv="100" ctrlrange="-1 1"/>
    <velocity name="z1_joint6_vel" joint="z1_joint6" kv="100" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
