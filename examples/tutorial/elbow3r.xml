<!-- Tutorial (docs/tutorials/your-arm.md): the MJCF of elbow3r.toml, written by hand with the rule of
     docs/spec.md, "Placing the frame sites": each link's body frame is DH frame i-1 at q = 0, its hinge
     about the body's z axis; DH frame i sits in it at pos = (a_i, 0, d_i) with
     xyaxes = "1 0 0  0 cos(alpha_i) sin(alpha_i)", and the next body is placed exactly there. -->
<mujoco model="elbow3r">
  <compiler angle="radian"/>
  <option timestep="0.001" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <joint type="hinge" axis="0 0 1" armature="0" damping="0"/>
    <geom contype="0" conaffinity="0" type="capsule" size="0.03"/>
  </default>
  <worldbody>
    <site name="frame0"/>
    <body name="column">
      <joint name="shoulder_pan"/>
      <inertial pos="0 0 0.2" xyaxes="1 0 0 0 0 1" mass="3.0" diaginertia="0.04 0.01 0.04"/>
      <geom fromto="0 0 0 0 0 0.4"/>
      <site name="frame1" pos="0 0 0.4" xyaxes="1 0 0 0 0 1"/>               <!-- alpha1 = pi/2 -->
      <body name="upper_arm" pos="0 0 0.4" xyaxes="1 0 0 0 0 1">
        <joint name="shoulder_lift"/>
        <inertial pos="0.25 0 0" mass="2.0" diaginertia="0.002 0.042 0.042"/>
        <geom fromto="0 0 0 0.5 0 0"/>
        <site name="frame2" pos="0.5 0 0"/>
        <body name="forearm" pos="0.5 0 0">
          <joint name="elbow"/>
          <inertial pos="0.2 0 0" mass="1.5" diaginertia="0.001 0.02 0.02"/>
          <geom fromto="0 0 0 0.4 0 0"/>
          <site name="frame3" pos="0.4 0 0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
