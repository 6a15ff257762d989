<!-- The robot world: the PR2 (models/pr2/pr2.xml, generated from pr2.urdf), the card on its
     stand with the ring (models/puzzle/puzzle.xml), floor and lights. -->
<mujoco model="tangle_scene">
  <include file="pr2/pr2.xml"/>
  <include file="puzzle/puzzle.xml"/>
  <compiler angle="radian" autolimits="true"/>
  <!-- impratio 1000: friction constraints 1000x harder than normal ones, so a held ring does not
       creep through the pads under its own weight (MuJoCo's soft friction slides at a rate set by
       this ratio; 10 lets the ring turn ~14 mm in a 15 s hold, 1000 under 0.6 mm).
       docs/physics.md has the measurements. -->
  <option timestep="0.002" integrator="implicit" cone="elliptic" impratio="1000"/>
  <!-- Contacts: a few hundred at most. njmax sizes efc_AR (njmax^2 doubles per mjData): keep it modest. -->
  <size nconmax="1000" njmax="1000"/>
  <visual>
    <global offwidth="1920" offheight="1080" azimuth="200" elevation="-25"/>
    <quality shadowsize="4096"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.62 0.64 0.66" rgb2="0.52 0.54 0.57"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="table" rgba="0.45 0.32 0.22 1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.78" rgb2="0.12 0.14 0.18"
             width="512" height="512"/>
  </asset>
  <worldbody>
    <!-- size's third value is the plane's render grid only (collision is the infinite plane):
         MuJoCo draws the floor as (8 m / spacing)^2 quads in every pass. 0.05 m made 25600 quads,
         ~8 ms of a 640x480 frame under llvmpipe; 0.5 m (256 quads) changes pixels by at most 3/255
         (docs/rendering.md, "Where the time goes"). -->
    <geom name="floor" type="plane" size="4 4 0.5" material="floor" contype="1" conaffinity="1"/>
    <light name="sun" pos="1 -1 3" dir="-0.3 0.3 -1" directional="true" castshadow="true"/>
    <light name="fill" pos="-1 1 2.5" dir="0.4 -0.3 -1" directional="true" castshadow="false"
           diffuse="0.3 0.3 0.3"/>
    <camera name="overview" pos="1.9 -1.25 1.75" xyaxes="0.6278 0.7784 0 -0.3206 0.2585 0.9112" fovy="45"/>
    <!-- A small table for free goals: a rail-like top (200 x 50 mm) narrower than the ring, so a
         gripper can take a resting ring where it overhangs; in front of the card, low and to the
         robot's right, clear of every arm path of the four problems and within both arms' reach.
         Static world body: a scenario's card_pose does not move it. docs/physics.md: why.
         Contacts as the card's (scripts/gen_puzzle.py CARD_CONTACT): stiff, outranking the ring's. -->
    <body name="table" pos="0.48 -0.1 0.6">
      <geom name="table_top" type="box" size="0.1 0.025 0.01" material="table" contype="1" conaffinity="1"
            condim="4" friction="1 0.02 0.001" solref="0.005 1" priority="1"/>
      <geom name="table_post" type="box" pos="-0.02 0 -0.305" size="0.02 0.02 0.295" material="table" contype="1" conaffinity="1"
            condim="4" friction="1 0.02 0.001" solref="0.005 1" priority="1"/>
    </body>
    <camera name="card_close" pos="1.35 -0.55 1.35" xyaxes="0.6017 0.7987 0 -0.2856 0.2152 0.9339" fovy="40"/>
  </worldbody>
  <!-- The torso and head hold still (the planners move only the arms and grippers). -->
  <equality>
    <joint name="hold_torso" joint1="torso_lift_joint" polycoef="0.2 0 0 0 0"/>
    <joint name="hold_head_pan" joint1="head_pan_joint" polycoef="0 0 0 0 0"/>
    <joint name="hold_head_tilt" joint1="head_tilt_joint" polycoef="0 0 0 0 0"/>
    <!-- Grasps and supports for physics playback (sim/executor): switched on at run time with
         their anchor written from the current relative pose (m->eq_active, m->eq_data). -->
    <!-- Stiff welds: with the default solref the ring sags ~1 mm in a hold, more per re-weld. -->
    <weld name="grasp_right" body1="r_gripper_palm_link" body2="ring" active="false" solref="0.004 1" solimp="0.99 0.999 0.001"/>
    <weld name="grasp_left" body1="l_gripper_palm_link" body2="ring" active="false" solref="0.004 1" solimp="0.99 0.999 0.001"/>
    <weld name="ring_fixture" body1="ring" active="false" solref="0.004 1" solimp="0.99 0.999 0.001"/>
  </equality>
  <!-- qpos: torso, head pan/tilt, right arm (7), right fingers (4), left arm (7), left fingers (4),
       ring free joint (7). Arm poses from pr2_tuck_arms_action (../shared fact sheet, section 6):
       "side" = untucked, "tucked" = tucked; "home" = side arms with the ring at its default. -->
  <keyframe>
    <key name="home" qpos="0.2 0 0  -0.4 1.0 0.0 -2.05 0.0 -0.1 0.0  0.3 0.3 0.3 0.3  0.4 1.0 0.0 -2.05 0.0 -0.1 0.0  0.3 0.3 0.3 0.3  0.65 -0.08 1.03 -0.707106781 0.707106781 0 0"/>
    <key name="side" qpos="0.2 0 0  -0.4 1.0 0.0 -2.05 0.0 -0.1 0.0  0.3 0.3 0.3 0.3  0.4 1.0 0.0 -2.05 0.0 -0.1 0.0  0.3 0.3 0.3 0.3  0.65 -0.08 1.03 -0.707106781 0.707106781 0 0"/>
    <key name="tucked" qpos="0.2 0 0  -0.023593 1.10728 -1.5566882 -2.124408 -1.4175 -1.8417 0.21436  0.0 0.0 0.0 0.0  0.06024 1.248526 1.78907 -1.683386 -1.7343417 -0.0962141 -0.0864407  0.0 0.0 0.0 0.0  0.65 -0.08 1.03 -0.707106781 0.707106781 0 0"/>
  </keyframe>
</mujoco>
