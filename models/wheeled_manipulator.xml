<!--
  A KUKA youBot-like mobile manipulator (public specifications, DESIGN.md):
  holonomic base as slide x, slide y and hinge yaw joints driven by velocity
  actuators; a 5-DoF arm (yaw, three pitch joints, wrist roll) with the joint
  offsets of youbot_description and the authors' joint limits; a depth camera
  at the end effector looking along the last link's axis.

  Zero pose: arm straight up. Robot geoms are in group 2, which the depth
  camera does not render (the robot never maps itself). Robot geoms collide
  with obstacles (contype 2 / conaffinity 1) but not with each other or the floor.
  Loadable on its own and composed into scenes by focusnbv.
-->
<mujoco model="wheeled_manipulator">
  <compiler angle="degree" autolimits="true"/>
  <default>
    <default class="wm">
      <geom group="2" contype="2" conaffinity="1" rgba="0.9 0.55 0.1 1" density="800"/>
      <joint damping="0" armature="0.05"/>
    </default>
  </default>
  <worldbody>
    <body name="base_link" pos="0 0 0.084" childclass="wm">
      <joint name="base_x" type="slide" axis="1 0 0"/>
      <joint name="base_y" type="slide" axis="0 1 0"/>
      <joint name="base_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="22" diaginertia="0.3 0.6 0.8"/>
      <geom name="base_body" type="box" size="0.29 0.19 0.05" pos="0 0 0.0"/>
      <geom name="wheel_fl" type="cylinder" size="0.05 0.025" pos="0.228 0.158 -0.034" euler="90 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom name="wheel_fr" type="cylinder" size="0.05 0.025" pos="0.228 -0.158 -0.034" euler="90 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom name="wheel_rl" type="cylinder" size="0.05 0.025" pos="-0.228 0.158 -0.034" euler="90 0 0" rgba="0.1 0.1 0.1 1"/>
      <geom name="wheel_rr" type="cylinder" size="0.05 0.025" pos="-0.228 -0.158 -0.034" euler="90 0 0" rgba="0.1 0.1 0.1 1"/>
      <site name="base_center" pos="0 0 0" size="0.01" group="5"/>
      <body name="arm_link_0" pos="0.143 0 0.046">
        <geom name="arm_link_0_geom" type="cylinder" size="0.06 0.03" pos="0 0 0.03"/>
        <body name="arm_link_1" pos="0 0 0.096" gravcomp="1">
          <joint name="arm_joint_1" type="hinge" axis="0 0 1" range="-169 169"/>
          <geom name="arm_link_1_geom" type="cylinder" size="0.05 0.01" pos="0 0 0.0"/>
          <body name="arm_link_2" pos="0.033 0 0.019" gravcomp="1">
            <joint name="arm_joint_2" type="hinge" axis="0 1 0" range="-90 75"/>
            <geom name="arm_link_2_geom" type="capsule" fromto="0 0 0 0 0 0.155" size="0.035"/>
            <body name="arm_link_3" pos="0 0 0.155" gravcomp="1">
              <joint name="arm_joint_3" type="hinge" axis="0 1 0" range="-131 131"/>
              <geom name="arm_link_3_geom" type="capsule" fromto="0 0 0 0 0 0.135" size="0.03"/>
              <body name="arm_link_4" pos="0 0 0.135" gravcomp="1">
                <joint name="arm_joint_4" type="hinge" axis="0 1 0" range="-102 102"/>
                <geom name="arm_link_4_geom" type="capsule" fromto="0 0 0 0 0 0.08" size="0.03"/>
                <body name="arm_link_5" pos="0 0 0.08" gravcomp="1">
                  <joint name="arm_joint_5" type="hinge" axis="0 0 1" range="-90 90"/>
                  <geom name="gripper_palm" type="box" size="0.03 0.045 0.02" pos="0 0 0.02"/>
                  <body name="end_effector" pos="0 0 0.05" gravcomp="1">
                    <geom name="camera_housing" type="box" size="0.02 0.04 0.012" pos="0 0 -0.012" rgba="0.15 0.15 0.15 1"/>
                    <site name="camera_site" pos="0 0 0" size="0.01" group="5"/>
                    <!-- MuJoCo cameras look along local -z: this one looks along the link's +z,
                         with image up = -x of the link (world up when the arm points forward). -->
                    <camera name="depth_camera" pos="0 0 0" xyaxes="0 -1 0 -1 0 0" fovy="60"/>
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
    <velocity name="base_x_vel" joint="base_x" kv="2000" ctrlrange="-1 1"/>
    <velocity name="base_y_vel" joint="base_y" kv="2000" ctrlrange="-1 1"/>
    <velocity name="base_yaw_vel" joint="base_yaw" kv="500" ctrlrange="-1 1"/>
    <velocity name="arm_joint_1_vel" joint="arm_joint_1" kv="50" ctrlrange="-1 1"/>
    <velocity name="arm_joint_2_vel" joint="arm_joint_2" kv="50" ctrlrange="-1 1"/>
    <velocity name="arm_joint_3_vel" joint="arm_joint_3" kv="50" ctrlrange="-1 1"/>
    <velocity name="arm_joint_4_vel" joint="arm_joint_4" kv="50" ctrlrange="-1 1"/>
    <velocity name="arm_joint_5_vel" joint="arm_joint_5" kv="50" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
