<!-- The Phantom Omni of Table 3.3 (firmware/model/phantom_omni.hpp) for MuJoCo 2.2: a rigid
     serial chain whose joint-space M(q) and G(q) equal the thesis's lumped model, so that
     MuJoCo and our plant integrate the same equations (tests/component/test_mujoco_plant.cpp,
     tests/bench/bench_mujoco.cpp).

     Joints as in our model: q1 yaw about the vertical z, q2 the upper arm's elevation, q3 the
     forearm's angle relative to the upper arm, both about -y at q1 = 0 (the axis
     z1 = [s1, -c1, 0] of (3.23)); every link points along its body's +x.

     A dynamically equivalent chain, not the device's geometry. The table cannot be a serial
     chain with the elbow at l2 = 0.135 m: there, the forearm's first moment m3 d3 would set
     both the coupling theta4 = m3 d3 l2 and the gravity term theta6 = m3 d3, and
     theta4 / l2 = 2.96e-3 kg m is not theta6 = 5.2e-3 kg m (on the device the forearm is
     driven through a parallelogram from the base, which a kinematic tree cannot hold). With
     the elbow at L = theta4 / theta6 both hold; the end-effector geometry (l2, l3) is the
     firmware's and does not enter the joint-space dynamics. Mass parameters, with d3 = 0.05 m
     and d2 = 0.04 m chosen:
       L     = theta4 / theta6                            = 0.0769230769230769 m
       m3    = theta6 / d3                                 = 0.104 kg
       I3,y  = theta3 - m3 d3^2                            = 7.74e-3 kg m^2 (about the joint)
       m2    = (theta5 - m3 L) / d2                        = 0.0275 kg
       I2,y  = theta2 - m2 d2^2 - m3 L^2                   = 6.340615384615385e-3 kg m^2
       I,x   = 1e-4 kg m^2 along each link; I,z = I,x + I,y (a lamina in the link's x-z plane:
               the yaw inertia then varies as theta2 c2^2 and theta3 c23^2, as in h11)
       I1,z  = theta1 - I2,x - I3,x                        = 3.5e-3 kg m^2
     and g = 9.8 N/kg (Table 3.3). No friction, limits, armature, damping or contacts: the
     rigid-body plant (friction = "none", hard stops off). -->
<mujoco model="phantom_omni_table_3_3">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="1e-4" integrator="RK4" gravity="0 0 -9.8">
    <flag contact="disable" constraint="disable" frictionloss="disable"/>
  </option>
  <default>
    <geom contype="0" conaffinity="0" rgba="0.7 0.7 0.75 1"/>
    <joint limited="false" damping="0" armature="0"/>
  </default>
  <worldbody>
    <body name="base_yaw" pos="0 0 0">
      <joint name="q1" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="0.1" diaginertia="3.5e-3 3.5e-3 3.5e-3"/>
      <geom type="cylinder" size="0.02 0.01"/>
      <body name="upper_arm" pos="0 0 0">
        <joint name="q2" type="hinge" axis="0 -1 0"/>
        <inertial pos="0.04 0 0" mass="0.0275"
                  diaginertia="1e-4 6.340615384615385e-3 6.440615384615385e-3"/>
        <geom type="capsule" fromto="0 0 0 0.0769230769230769 0 0" size="0.006"/>
        <body name="forearm" pos="0.0769230769230769 0 0">
          <joint name="q3" type="hinge" axis="0 -1 0"/>
          <inertial pos="0.05 0 0" mass="0.104" diaginertia="1e-4 7.74e-3 7.84e-3"/>
          <geom type="capsule" fromto="0 0 0 0.13 0 0" size="0.005"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
