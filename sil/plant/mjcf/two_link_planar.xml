<!-- The 2-link planar arm of §3.3.3 (firmware/model/two_link_planar.hpp, data of [78]) for
     MuJoCo 2.2: two links in the x-y plane, both joints about z, gravity along -y, so that
     U = (m1 lc1 + m2 l1) g s1 + m2 lc2 g s12 as in our model. l1 = 1, lc1 = lc2 = 0.5 m,
     m1 = 0.5, m2 = 1.5 kg, I1 = I2 = 5 kg m^2 about each link's centre of mass (only the
     z moment enters planar motion; x and y are set equal to it to form a valid tensor), g = 9.8.
     No friction, limits, armature, damping or contacts: the rigid-body plant. -->
<mujoco model="two_link_planar_3_3_3">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="1e-4" integrator="RK4" gravity="0 -9.8 0">
    <flag contact="disable" constraint="disable" frictionloss="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <joint limited="false" damping="0" armature="0"/>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 0 1"/>
      <inertial pos="0.5 0 0" mass="0.5" diaginertia="5 5 5"/>
      <geom type="capsule" fromto="0 0 0 1.0 0 0" size="0.03"/>
      <body name="link2" pos="1.0 0 0">
        <joint name="q2" type="hinge" axis="0 0 1"/>
        <inertial pos="0.5 0 0" mass="1.5" diaginertia="5 5 5"/>
        <geom type="capsule" fromto="0 0 0 0.8 0 0" size="0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>
