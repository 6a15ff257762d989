<!-- Object-only world for level-1 (ring) planning: card, stand and ring, no robot. -->
<mujoco model="ring_card">
  <include file="puzzle.xml"/>
  <option timestep="0.002"/>
  <size nconmax="400" njmax="800"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <worldbody>
    <light name="key" pos="0 0 3" dir="0 0 -1" directional="true"/>
    <camera name="card_front" pos="0.1 0 1.05" xyaxes="0 -1 0 0.2 0 1" fovy="40"/>
  </worldbody>
</mujoco>
