<!-- A planar seven-link walker for benchmarks/bench_loop.py's cost comparison only:
     upper body 40.7 kg / 0.5 m, thighs 6 kg / 0.4 m, shanks 2.8 kg / 0.4 m, feet 0.87 kg
     (heel 0.05 m, toe 0.15 m from the ankle), as walker_sim's defaults; the hip slides in
     x and z and the body pitches about y; six position-servo joints. Not walker_sim's model
     (no knee lock, soft contacts): a comparable amount of stepping per 2 ms. -->
<mujoco model="planar_walker">
  <option timestep="0.002" gravity="0 0 -9.81" integrator="RK4"/>
  <default>
    <joint damping="0.5" armature="0.01"/>
    <geom contype="1" conaffinity="1" friction="0.8 0.005 0.0001"/>
    <position kp="300" ctrlrange="-1.5 1.5"/>
  </default>
  <worldbody>
    <geom name="ground" type="plane" size="50 1 0.1"/>
    <body name="hip" pos="0 0 0.86">
      <joint name="x" type="slide" axis="1 0 0"/>
      <joint name="z" type="slide" axis="0 0 1"/>
      <joint name="pitch" type="hinge" axis="0 1 0"/>
      <geom name="body" type="capsule" fromto="0 0 0 0 0 0.5" size="0.05" mass="40.7"/>
      <body name="left_thigh">
        <joint name="left_hip" type="hinge" axis="0 1 0" range="-1.5 1.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.04" mass="6"/>
        <body name="left_shank" pos="0 0 -0.4">
          <joint name="left_knee" type="hinge" axis="0 1 0" range="-2.0 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.03" mass="2.8"/>
          <body name="left_foot" pos="0 0 -0.4">
            <joint name="left_ankle" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
            <geom type="capsule" fromto="-0.05 0 -0.03 0.15 0 -0.03" size="0.02" mass="0.87"/>
          </body>
        </body>
      </body>
      <body name="right_thigh">
        <joint name="right_hip" type="hinge" axis="0 1 0" range="-1.5 1.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.04" mass="6"/>
        <body name="right_shank" pos="0 0 -0.4">
          <joint name="right_knee" type="hinge" axis="0 1 0" range="-2.0 0"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.4" size="0.03" mass="2.8"/>
          <body name="right_foot" pos="0 0 -0.4">
            <joint name="right_ankle" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
            <geom type="capsule" fromto="-0.05 0 -0.03 0.15 0 -0.03" size="0.02" mass="0.87"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="left_thigh" body2="right_thigh"/>
  </contact>
  <actuator>
    <position joint="left_hip"/>
    <position joint="left_knee"/>
    <position joint="left_ankle"/>
    <position joint="right_hip"/>
    <position joint="right_knee"/>
    <position joint="right_ankle"/>
  </actuator>
</mujoco>
