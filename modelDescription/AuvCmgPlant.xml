<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AuvCmgPlant" guid="{45c3175f-2f27-f4b9-4162-c2e46678d99a}" description="REMUS-class AUV in 6 DOF (Prestero hydrodynamics, metacentric restoring moment, disturbances, time-varying inertia) with an internal pyramid cluster of four single-gimbal control moment gyros" author="auv-cmg-fmu developers" version="0.1.0" copyright="auv-cmg-fmu developers" license="MIT OR Apache-2.0" generationTool="auv-cmg-fmu 0.1.0 (fmu-runtime)" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="structured" numberOfEventIndicators="3">
  <ModelExchange modelIdentifier="AuvCmgPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="AuvCmgPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: calls that return fmi2Error or fmi2Fatal, with the reason"/>
    <Category name="logStatusWarning" description="Warnings: calls that return fmi2Warning, with the reason"/>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialization, reset, termination, state save/restore"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="delta_dot_cmd[1]" valueReference="0" description="Gimbal rate command, gimbal 1 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot_cmd[2]" valueReference="1" description="Gimbal rate command, gimbal 2 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot_cmd[3]" valueReference="2" description="Gimbal rate command, gimbal 3 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot_cmd[4]" valueReference="3" description="Gimbal rate command, gimbal 4 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_u" valueReference="4" description="Propeller thrust along body x" causality="input" variability="continuous">
      <Real unit="N" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext[1]" valueReference="5" description="Extra external torque about body x, added to d(t)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext[2]" valueReference="6" description="Extra external torque about body y, added to d(t)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="d_ext[3]" valueReference="7" description="Extra external torque about body z, added to d(t)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta1[1]" valueReference="8" description="Position north (earth frame, NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" nominal="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta1[2]" valueReference="9" description="Position east (earth frame, NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" nominal="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta1[3]" valueReference="10" description="Position down (earth frame, NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" nominal="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="11" description="Attitude quaternion xi1 (body to earth, scalar last)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="12" description="Attitude quaternion xi2 (body to earth, scalar last)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="13" description="Attitude quaternion xi3 (body to earth, scalar last)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="14" description="Attitude quaternion eta, the scalar part" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="nu1[1]" valueReference="15" description="Surge velocity u (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="nu1[2]" valueReference="16" description="Sway velocity v (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="nu1[3]" valueReference="17" description="Heave velocity w (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="nu2[1]" valueReference="18" description="Roll rate p (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="nu2[2]" valueReference="19" description="Pitch rate q (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="nu2[3]" valueReference="20" description="Yaw rate r (body frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" nominal="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="delta[1]" valueReference="21" description="Gimbal angle 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="delta[2]" valueReference="22" description="Gimbal angle 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="delta[3]" valueReference="23" description="Gimbal angle 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="delta[4]" valueReference="24" description="Gimbal angle 4" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="euler[1]" valueReference="25" description="Roll angle phi = atan2(E32, E33)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="euler[2]" valueReference="26" description="Pitch angle theta = -asin(E31)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="euler[3]" valueReference="27" description="Yaw angle psi = atan2(E21, E11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="h_cmg[1]" valueReference="28" description="CMG cluster angular momentum H, body x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="h_cmg[2]" valueReference="29" description="CMG cluster angular momentum H, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="h_cmg[3]" valueReference="30" description="CMG cluster angular momentum H, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cmg[1]" valueReference="31" description="CMG torque on the vehicle -J0 C(delta) delta_dot, body x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cmg[2]" valueReference="32" description="CMG torque on the vehicle -J0 C(delta) delta_dot, body y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_cmg[3]" valueReference="33" description="CMG torque on the vehicle -J0 C(delta) delta_dot, body z" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot[1]" valueReference="34" description="Applied gimbal rate 1 (after dead zone, clamp, effectiveness, stuck)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot[2]" valueReference="35" description="Applied gimbal rate 2 (after dead zone, clamp, effectiveness, stuck)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot[3]" valueReference="36" description="Applied gimbal rate 3 (after dead zone, clamp, effectiveness, stuck)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="delta_dot[4]" valueReference="37" description="Applied gimbal rate 4 (after dead zone, clamp, effectiveness, stuck)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="d[1]" valueReference="38" description="Disturbance d(t) about body x (without d_ext)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="d[2]" valueReference="39" description="Disturbance d(t) about body y (without d_ext)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="d[3]" valueReference="40" description="Disturbance d(t) about body z (without d_ext)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="sing_measure" valueReference="41" description="Singular measure det(C C^T) of the CMG Jacobian (0 at a singularity)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="l_earth[1]" valueReference="42" description="Total angular momentum R(q)(I nu2 + H), earth x (rigid-body inertia only)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="l_earth[2]" valueReference="43" description="Total angular momentum R(q)(I nu2 + H), earth y (rigid-body inertia only)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="l_earth[3]" valueReference="44" description="Total angular momentum R(q)(I nu2 + H), earth z (rigid-body inertia only)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m.s"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="45" description="Vehicle mass" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg" min="1e-6" start="30.48"/>
    </ScalarVariable>
    <ScalarVariable name="Ix" valueReference="46" description="Rigid-body roll inertia (constant part)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg.m2" min="1e-9" start="0.177"/>
    </ScalarVariable>
    <ScalarVariable name="Iy" valueReference="47" description="Rigid-body pitch inertia (constant part)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg.m2" min="1e-9" start="3.45"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="48" description="Rigid-body yaw inertia (constant part)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="kg.m2" min="1e-9" start="3.45"/>
    </ScalarVariable>
    <ScalarVariable name="h_meta" valueReference="49" description="Metacentric height h (= zG), restoring moment m g h" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="50" description="Gravitational acceleration" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m/s2" start="9.8"/>
    </ScalarVariable>
    <ScalarVariable name="X_ud" valueReference="51" description="Surge added mass X_u-dot (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-0.93"/>
    </ScalarVariable>
    <ScalarVariable name="X_uu" valueReference="52" description="Surge drag X_u|u| (kg/m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.62"/>
    </ScalarVariable>
    <ScalarVariable name="X_qq" valueReference="53" description="X_qq, multiplies q^2 (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="X_rr" valueReference="54" description="X_rr, multiplies r^2 (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="X_vr" valueReference="55" description="X_vr (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="35.5"/>
    </ScalarVariable>
    <ScalarVariable name="X_wq" valueReference="56" description="X_wq (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-35.5"/>
    </ScalarVariable>
    <ScalarVariable name="Y_vd" valueReference="57" description="Sway added mass Y_v-dot (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-35.5"/>
    </ScalarVariable>
    <ScalarVariable name="Y_rd" valueReference="58" description="Y_r-dot (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.93"/>
    </ScalarVariable>
    <ScalarVariable name="Y_vv" valueReference="59" description="Sway drag Y_v|v| (kg/m); preset B: -131" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1310.0"/>
    </ScalarVariable>
    <ScalarVariable name="Y_rr" valueReference="60" description="Y_r|r| (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.632"/>
    </ScalarVariable>
    <ScalarVariable name="Y_uv" valueReference="61" description="Y_uv (kg/m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-28.6"/>
    </ScalarVariable>
    <ScalarVariable name="Y_ur" valueReference="62" description="Y_ur (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="5.22"/>
    </ScalarVariable>
    <ScalarVariable name="Y_wp" valueReference="63" description="Y_wp (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="35.5"/>
    </ScalarVariable>
    <ScalarVariable name="Y_pq" valueReference="64" description="Y_pq (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.93"/>
    </ScalarVariable>
    <ScalarVariable name="Z_wd" valueReference="65" description="Heave added mass Z_w-dot (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-35.5"/>
    </ScalarVariable>
    <ScalarVariable name="Z_qd" valueReference="66" description="Z_q-dot (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="Z_uw" valueReference="67" description="Z_uw (kg/m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-28.6"/>
    </ScalarVariable>
    <ScalarVariable name="Z_ww" valueReference="68" description="Heave drag Z_w|w| (kg/m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-131.0"/>
    </ScalarVariable>
    <ScalarVariable name="Z_qq" valueReference="69" description="Z_q|q| (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-0.632"/>
    </ScalarVariable>
    <ScalarVariable name="Z_uq" valueReference="70" description="Z_uq (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-5.22"/>
    </ScalarVariable>
    <ScalarVariable name="Z_vp" valueReference="71" description="Z_vp (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-35.5"/>
    </ScalarVariable>
    <ScalarVariable name="Z_rp" valueReference="72" description="Z_rp (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.93"/>
    </ScalarVariable>
    <ScalarVariable name="K_pd" valueReference="73" description="Roll added inertia K_p-dot (kg.m2); preset B: -0.0141" causality="parameter" variability="tunable" initial="exact">
      <Real start="-0.0704"/>
    </ScalarVariable>
    <ScalarVariable name="K_pp" valueReference="74" description="Roll drag K_p|p| (kg.m2); preset B: -0.0013" causality="parameter" variability="tunable" initial="exact">
      <Real start="-0.13"/>
    </ScalarVariable>
    <ScalarVariable name="M_wd" valueReference="75" description="M_w-dot (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="M_qd" valueReference="76" description="Pitch added inertia M_q-dot (kg.m2)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-4.88"/>
    </ScalarVariable>
    <ScalarVariable name="M_ww" valueReference="77" description="M_w|w| (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="3.18"/>
    </ScalarVariable>
    <ScalarVariable name="M_qq" valueReference="78" description="Pitch drag M_q|q| (kg.m2); preset B: -9.40" causality="parameter" variability="tunable" initial="exact">
      <Real start="-188.0"/>
    </ScalarVariable>
    <ScalarVariable name="M_uq" valueReference="79" description="M_uq (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-2.0"/>
    </ScalarVariable>
    <ScalarVariable name="M_vp" valueReference="80" description="M_vp (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="M_rp" valueReference="81" description="M_rp (kg.m2)" causality="parameter" variability="tunable" initial="exact">
      <Real start="4.86"/>
    </ScalarVariable>
    <ScalarVariable name="N_vd" valueReference="82" description="N_v-dot (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="1.93"/>
    </ScalarVariable>
    <ScalarVariable name="N_rd" valueReference="83" description="Yaw added inertia N_r-dot (kg.m2)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-4.88"/>
    </ScalarVariable>
    <ScalarVariable name="N_uv" valueReference="84" description="N_uv (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-24.0"/>
    </ScalarVariable>
    <ScalarVariable name="N_vv" valueReference="85" description="N_v|v| (kg)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-3.18"/>
    </ScalarVariable>
    <ScalarVariable name="N_rr" valueReference="86" description="Yaw drag N_r|r| (kg.m2); preset B: -9.40" causality="parameter" variability="tunable" initial="exact">
      <Real start="-94.0"/>
    </ScalarVariable>
    <ScalarVariable name="N_wp" valueReference="87" description="N_wp (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-1.93"/>
    </ScalarVariable>
    <ScalarVariable name="N_ur" valueReference="88" description="N_ur (kg.m)" causality="parameter" variability="tunable" initial="exact">
      <Real start="-2.0"/>
    </ScalarVariable>
    <ScalarVariable name="J0" valueReference="89" description="Angular momentum of each gyro (see docs/MOMENTUM.md for the sizing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s" min="0.0" start="300.0"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="90" description="Pyramid skew angle, acos(1/sqrt 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.9553166181245092"/>
    </ScalarVariable>
    <ScalarVariable name="rate_max" valueReference="91" description="Gimbal rate limit; commands are clamped to +-rate_max" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_sig[1]" valueReference="92" description="Sign-disturbance amplitude, x (Case 2: 0.1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_sig[2]" valueReference="93" description="Sign-disturbance amplitude, y (Case 2: 0.1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="c_sig[3]" valueReference="94" description="Sign-disturbance amplitude, z (Case 2: 0.1)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[1]" valueReference="95" description="Sinusoidal disturbance amplitude, x" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[2]" valueReference="96" description="Sinusoidal disturbance amplitude, y (Case 2: 2)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[3]" valueReference="97" description="Sinusoidal disturbance amplitude, z (Case 2: 3)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_d[1]" valueReference="98" description="Sinusoidal disturbance frequency, x" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="w_d[2]" valueReference="99" description="Sinusoidal disturbance frequency, y" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="w_d[3]" valueReference="100" description="Sinusoidal disturbance frequency, z" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="a_I[1]" valueReference="101" description="Inertia variation amplitude, x (Case 2: 0.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_I[2]" valueReference="102" description="Inertia variation amplitude, y (Case 2: 0.2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="a_I[3]" valueReference="103" description="Inertia variation amplitude, z (Case 2: 0.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_I[1]" valueReference="104" description="Inertia variation frequency, x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="w_I[2]" valueReference="105" description="Inertia variation frequency, y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="w_I[3]" valueReference="106" description="Inertia variation frequency, z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="eta1_0[1]" valueReference="107" description="Initial position north" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta1_0[2]" valueReference="108" description="Initial position east" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta1_0[3]" valueReference="109" description="Initial position down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_0[1]" valueReference="110" description="Initial attitude quaternion xi1 (normalised at initialization)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_0[2]" valueReference="111" description="Initial attitude quaternion xi2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_0[3]" valueReference="112" description="Initial attitude quaternion xi3" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="q_0[4]" valueReference="113" description="Initial attitude quaternion eta (scalar)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu1_0[1]" valueReference="114" description="Initial surge velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu1_0[2]" valueReference="115" description="Initial sway velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu1_0[3]" valueReference="116" description="Initial heave velocity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu2_0[1]" valueReference="117" description="Initial roll rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu2_0[2]" valueReference="118" description="Initial pitch rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="nu2_0[3]" valueReference="119" description="Initial yaw rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_0[1]" valueReference="120" description="Initial gimbal angle 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_0[2]" valueReference="121" description="Initial gimbal angle 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_0[3]" valueReference="122" description="Initial gimbal angle 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="delta_0[4]" valueReference="123" description="Initial gimbal angle 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="h_max" valueReference="124" description="Longest internal RK4 step; each communication step is split into ceil(H/h_max) equal steps" causality="parameter" variability="tunable" initial="exact">
      <Real unit="s" min="1e-7" max="1.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="dead_zone" valueReference="125" description="Gimbal dead zone: |cmd| &lt;= dead_zone gives no rate, larger commands give cmd - sign(cmd)*dead_zone" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="effectiveness[1]" valueReference="126" description="Gimbal-rate effectiveness, gimbal 1: applied rate = effectiveness * clamp(dead-zoned cmd)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="effectiveness[2]" valueReference="127" description="Gimbal-rate effectiveness, gimbal 2: applied rate = effectiveness * clamp(dead-zoned cmd)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="effectiveness[3]" valueReference="128" description="Gimbal-rate effectiveness, gimbal 3: applied rate = effectiveness * clamp(dead-zoned cmd)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="effectiveness[4]" valueReference="129" description="Gimbal-rate effectiveness, gimbal 4: applied rate = effectiveness * clamp(dead-zoned cmd)" causality="parameter" variability="tunable" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="stuck[1]" valueReference="130" description="Gimbal 1 stuck: its applied rate is 0 whatever the command" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="stuck[2]" valueReference="131" description="Gimbal 2 stuck: its applied rate is 0 whatever the command" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="stuck[3]" valueReference="132" description="Gimbal 3 stuck: its applied rate is 0 whatever the command" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="stuck[4]" valueReference="133" description="Gimbal 4 stuck: its applied rate is 0 whatever the command" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="der(eta1[1])" valueReference="134" description="d/dt of eta1[1]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="der(eta1[2])" valueReference="135" description="d/dt of eta1[2]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="10"/>
    </ScalarVariable>
    <ScalarVariable name="der(eta1[3])" valueReference="136" description="d/dt of eta1[3]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="11"/>
    </ScalarVariable>
    <ScalarVariable name="der(q[1])" valueReference="137" description="d/dt of q[1]" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="12"/>
    </ScalarVariable>
    <ScalarVariable name="der(q[2])" valueReference="138" description="d/dt of q[2]" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="13"/>
    </ScalarVariable>
    <ScalarVariable name="der(q[3])" valueReference="139" description="d/dt of q[3]" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="14"/>
    </ScalarVariable>
    <ScalarVariable name="der(q[4])" valueReference="140" description="d/dt of q[4]" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="15"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu1[1])" valueReference="141" description="d/dt of nu1[1]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="16"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu1[2])" valueReference="142" description="d/dt of nu1[2]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="17"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu1[3])" valueReference="143" description="d/dt of nu1[3]" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="18"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu2[1])" valueReference="144" description="d/dt of nu2[1]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="19"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu2[2])" valueReference="145" description="d/dt of nu2[2]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="20"/>
    </ScalarVariable>
    <ScalarVariable name="der(nu2[3])" valueReference="146" description="d/dt of nu2[3]" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="21"/>
    </ScalarVariable>
    <ScalarVariable name="der(delta[1])" valueReference="147" description="d/dt of delta[1], the applied gimbal rate 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="22"/>
    </ScalarVariable>
    <ScalarVariable name="der(delta[2])" valueReference="148" description="d/dt of delta[2], the applied gimbal rate 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="23"/>
    </ScalarVariable>
    <ScalarVariable name="der(delta[3])" valueReference="149" description="d/dt of delta[3], the applied gimbal rate 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="24"/>
    </ScalarVariable>
    <ScalarVariable name="der(delta[4])" valueReference="150" description="d/dt of delta[4], the applied gimbal rate 4" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="25"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies="12 13 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="27" dependencies="12 13 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="28" dependencies="12 13 14 15" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="29" dependencies="22 23 24 25" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="30" dependencies="22 23 24 25" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="31" dependencies="22 23 24 25" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="32" dependencies="1 2 3 4 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="33" dependencies="1 2 3 4 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="34" dependencies="1 2 3 4 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="36" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="37" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="38" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="22 23 24 25" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="43" dependencies="12 13 14 15 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="44" dependencies="12 13 14 15 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="45" dependencies="12 13 14 15 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="135" dependencies="12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="136" dependencies="12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="137" dependencies="12 13 14 15 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="138" dependencies="12 13 14 15 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="139" dependencies="12 13 14 15 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="140" dependencies="12 13 14 15 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="141" dependencies="12 13 14 15 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="142" dependencies="5 16 17 18 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="143" dependencies="1 2 3 4 8 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="144" dependencies="1 2 3 4 7 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="145" dependencies="1 2 3 4 6 12 13 14 15 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="146" dependencies="1 2 3 4 7 12 13 14 15 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="147" dependencies="1 2 3 4 8 16 17 18 19 20 21 22 23 24 25" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="148" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="149" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="150" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="151" dependencies="4" dependenciesKind="dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="9" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="10" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="11" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="12" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="13" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="14" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="15" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="16" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="17" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="18" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="19" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="20" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="21" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="22" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="23" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="24" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="25" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="26" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="27" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="28" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="29" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="30" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="31" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="32" dependencies="1 2 3 4 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="33" dependencies="1 2 3 4 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="34" dependencies="1 2 3 4 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="35" dependencies="1 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="36" dependencies="2 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="37" dependencies="3 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="38" dependencies="4 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="39" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="40" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="41" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="42" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="43" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="44" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="45" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="135" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="136" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="137" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="138" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="139" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="140" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="141" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="142" dependencies="5 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="143" dependencies="1 2 3 4 8 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="144" dependencies="1 2 3 4 7 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="145" dependencies="1 2 3 4 6 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="146" dependencies="1 2 3 4 7 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="147" dependencies="1 2 3 4 8 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="148" dependencies="1 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="149" dependencies="2 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="150" dependencies="3 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
      <Unknown index="151" dependencies="4 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 127 128 129 130 131 132 133 134"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
