<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AuvCmgPlant" instantiationToken="{03c91da3-d9d1-6551-901f-1041f5352576}" description="REMUS-class AUV in 6 DOF (Prestero hydrodynamics, metacentric restoring moment, disturbances, time-varying inertia) with an internal pyramid cluster of four single-gimbal control moment gyros" author="auv-cmg-fmu developers" version="0.1.0" copyright="auv-cmg-fmu developers" license="MIT OR Apache-2.0" generationTool="auv-cmg-fmu 0.1.0 (fmu-runtime)" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="AuvCmgPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="AuvCmgPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Float64 name="time" valueReference="151" description="Simulation time, the independent variable" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="delta_dot_cmd" valueReference="0" description="[1] Gimbal rate command, gimbal 1 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied); [2] Gimbal rate command, gimbal 2 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied); [3] Gimbal rate command, gimbal 3 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied); [4] Gimbal rate command, gimbal 4 (dead zone, clamp to +-rate_max, effectiveness, stuck are applied)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="tau_u" valueReference="4" description="Propeller thrust along body x" causality="input" variability="continuous" unit="N" start="2.0"/>
    <Float64 name="d_ext" valueReference="5" description="[1] Extra external torque about body x, added to d(t); [2] Extra external torque about body y, added to d(t); [3] Extra external torque about body z, added to d(t)" causality="input" variability="continuous" unit="N.m" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="eta1" valueReference="8" description="[1] Position north (earth frame, NED); [2] Position east (earth frame, NED); [3] Position down (earth frame, NED)" causality="output" variability="continuous" initial="calculated" unit="m" nominal="10.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="11" description="[1] Attitude quaternion xi1 (body to earth, scalar last); [2] Attitude quaternion xi2 (body to earth, scalar last); [3] Attitude quaternion xi3 (body to earth, scalar last); [4] Attitude quaternion eta, the scalar part" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="nu1" valueReference="15" description="[1] Surge velocity u (body frame); [2] Sway velocity v (body frame); [3] Heave velocity w (body frame)" causality="output" variability="continuous" initial="calculated" unit="m/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nu2" valueReference="18" description="[1] Roll rate p (body frame); [2] Pitch rate q (body frame); [3] Yaw rate r (body frame)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s" nominal="0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="delta" valueReference="21" description="[1] Gimbal angle 1; [2] Gimbal angle 2; [3] Gimbal angle 3; [4] Gimbal angle 4" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="euler" valueReference="25" description="[1] Roll angle phi = atan2(E32, E33); [2] Pitch angle theta = -asin(E31); [3] Yaw angle psi = atan2(E21, E11)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="h_cmg" valueReference="28" description="[1] CMG cluster angular momentum H, body x; [2] CMG cluster angular momentum H, body y; [3] CMG cluster angular momentum H, body z" causality="output" variability="continuous" initial="calculated" unit="N.m.s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_cmg" valueReference="31" description="[1] CMG torque on the vehicle -J0 C(delta) delta_dot, body x; [2] CMG torque on the vehicle -J0 C(delta) delta_dot, body y; [3] CMG torque on the vehicle -J0 C(delta) delta_dot, body z" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="delta_dot" valueReference="34" description="[1] Applied gimbal rate 1 (after dead zone, clamp, effectiveness, stuck); [2] Applied gimbal rate 2 (after dead zone, clamp, effectiveness, stuck); [3] Applied gimbal rate 3 (after dead zone, clamp, effectiveness, stuck); [4] Applied gimbal rate 4 (after dead zone, clamp, effectiveness, stuck)" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="d" valueReference="38" description="[1] Disturbance d(t) about body x (without d_ext); [2] Disturbance d(t) about body y (without d_ext); [3] Disturbance d(t) about body z (without d_ext)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="sing_measure" valueReference="41" description="Singular measure det(C C^T) of the CMG Jacobian (0 at a singularity)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="l_earth" valueReference="42" description="[1] Total angular momentum R(q)(I nu2 + H), earth x (rigid-body inertia only); [2] Total angular momentum R(q)(I nu2 + H), earth y (rigid-body inertia only); [3] Total angular momentum R(q)(I nu2 + H), earth z (rigid-body inertia only)" causality="output" variability="continuous" initial="calculated" unit="N.m.s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="m" valueReference="45" description="Vehicle mass" causality="parameter" variability="tunable" initial="exact" unit="kg" min="1e-6" start="30.48"/>
    <Float64 name="Ix" valueReference="46" description="Rigid-body roll inertia (constant part)" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" min="1e-9" start="0.177"/>
    <Float64 name="Iy" valueReference="47" description="Rigid-body pitch inertia (constant part)" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" min="1e-9" start="3.45"/>
    <Float64 name="Iz" valueReference="48" description="Rigid-body yaw inertia (constant part)" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" min="1e-9" start="3.45"/>
    <Float64 name="h_meta" valueReference="49" description="Metacentric height h (= zG), restoring moment m g h" causality="parameter" variability="tunable" initial="exact" unit="m" start="0.02"/>
    <Float64 name="g" valueReference="50" description="Gravitational acceleration" causality="parameter" variability="tunable" initial="exact" unit="m/s2" start="9.8"/>
    <Float64 name="X_ud" valueReference="51" description="Surge added mass X_u-dot (kg)" causality="parameter" variability="tunable" initial="exact" start="-0.93"/>
    <Float64 name="X_uu" valueReference="52" description="Surge drag X_u|u| (kg/m)" causality="parameter" variability="tunable" initial="exact" start="-1.62"/>
    <Float64 name="X_qq" valueReference="53" description="X_qq, multiplies q^2 (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="X_rr" valueReference="54" description="X_rr, multiplies r^2 (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="X_vr" valueReference="55" description="X_vr (kg)" causality="parameter" variability="tunable" initial="exact" start="35.5"/>
    <Float64 name="X_wq" valueReference="56" description="X_wq (kg)" causality="parameter" variability="tunable" initial="exact" start="-35.5"/>
    <Float64 name="Y_vd" valueReference="57" description="Sway added mass Y_v-dot (kg)" causality="parameter" variability="tunable" initial="exact" start="-35.5"/>
    <Float64 name="Y_rd" valueReference="58" description="Y_r-dot (kg.m)" causality="parameter" variability="tunable" initial="exact" start="1.93"/>
    <Float64 name="Y_vv" valueReference="59" description="Sway drag Y_v|v| (kg/m); preset B: -131" causality="parameter" variability="tunable" initial="exact" start="-1310.0"/>
    <Float64 name="Y_rr" valueReference="60" description="Y_r|r| (kg.m)" causality="parameter" variability="tunable" initial="exact" start="0.632"/>
    <Float64 name="Y_uv" valueReference="61" description="Y_uv (kg/m)" causality="parameter" variability="tunable" initial="exact" start="-28.6"/>
    <Float64 name="Y_ur" valueReference="62" description="Y_ur (kg)" causality="parameter" variability="tunable" initial="exact" start="5.22"/>
    <Float64 name="Y_wp" valueReference="63" description="Y_wp (kg)" causality="parameter" variability="tunable" initial="exact" start="35.5"/>
    <Float64 name="Y_pq" valueReference="64" description="Y_pq (kg.m)" causality="parameter" variability="tunable" initial="exact" start="1.93"/>
    <Float64 name="Z_wd" valueReference="65" description="Heave added mass Z_w-dot (kg)" causality="parameter" variability="tunable" initial="exact" start="-35.5"/>
    <Float64 name="Z_qd" valueReference="66" description="Z_q-dot (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="Z_uw" valueReference="67" description="Z_uw (kg/m)" causality="parameter" variability="tunable" initial="exact" start="-28.6"/>
    <Float64 name="Z_ww" valueReference="68" description="Heave drag Z_w|w| (kg/m)" causality="parameter" variability="tunable" initial="exact" start="-131.0"/>
    <Float64 name="Z_qq" valueReference="69" description="Z_q|q| (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-0.632"/>
    <Float64 name="Z_uq" valueReference="70" description="Z_uq (kg)" causality="parameter" variability="tunable" initial="exact" start="-5.22"/>
    <Float64 name="Z_vp" valueReference="71" description="Z_vp (kg)" causality="parameter" variability="tunable" initial="exact" start="-35.5"/>
    <Float64 name="Z_rp" valueReference="72" description="Z_rp (kg.m)" causality="parameter" variability="tunable" initial="exact" start="1.93"/>
    <Float64 name="K_pd" valueReference="73" description="Roll added inertia K_p-dot (kg.m2); preset B: -0.0141" causality="parameter" variability="tunable" initial="exact" start="-0.0704"/>
    <Float64 name="K_pp" valueReference="74" description="Roll drag K_p|p| (kg.m2); preset B: -0.0013" causality="parameter" variability="tunable" initial="exact" start="-0.13"/>
    <Float64 name="M_wd" valueReference="75" description="M_w-dot (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="M_qd" valueReference="76" description="Pitch added inertia M_q-dot (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-4.88"/>
    <Float64 name="M_ww" valueReference="77" description="M_w|w| (kg)" causality="parameter" variability="tunable" initial="exact" start="3.18"/>
    <Float64 name="M_qq" valueReference="78" description="Pitch drag M_q|q| (kg.m2); preset B: -9.40" causality="parameter" variability="tunable" initial="exact" start="-188.0"/>
    <Float64 name="M_uq" valueReference="79" description="M_uq (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-2.0"/>
    <Float64 name="M_vp" valueReference="80" description="M_vp (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="M_rp" valueReference="81" description="M_rp (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="4.86"/>
    <Float64 name="N_vd" valueReference="82" description="N_v-dot (kg.m)" causality="parameter" variability="tunable" initial="exact" start="1.93"/>
    <Float64 name="N_rd" valueReference="83" description="Yaw added inertia N_r-dot (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-4.88"/>
    <Float64 name="N_uv" valueReference="84" description="N_uv (kg)" causality="parameter" variability="tunable" initial="exact" start="-24.0"/>
    <Float64 name="N_vv" valueReference="85" description="N_v|v| (kg)" causality="parameter" variability="tunable" initial="exact" start="-3.18"/>
    <Float64 name="N_rr" valueReference="86" description="Yaw drag N_r|r| (kg.m2); preset B: -9.40" causality="parameter" variability="tunable" initial="exact" start="-94.0"/>
    <Float64 name="N_wp" valueReference="87" description="N_wp (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.93"/>
    <Float64 name="N_ur" valueReference="88" description="N_ur (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-2.0"/>
    <Float64 name="J0" valueReference="89" description="Angular momentum of each gyro (see docs/MOMENTUM.md for the sizing)" causality="parameter" variability="fixed" initial="exact" unit="N.m.s" min="0.0" start="300.0"/>
    <Float64 name="beta" valueReference="90" description="Pyramid skew angle, acos(1/sqrt 3)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.9553166181245092"/>
    <Float64 name="rate_max" valueReference="91" description="Gimbal rate limit; commands are clamped to +-rate_max" causality="parameter" variability="tunable" initial="exact" unit="rad/s" displayUnit="deg/s" min="0.0" start="2.0"/>
    <Float64 name="c_sig" valueReference="92" description="[1] Sign-disturbance amplitude, x (Case 2: 0.1); [2] Sign-disturbance amplitude, y (Case 2: 0.1); [3] Sign-disturbance amplitude, z (Case 2: 0.1)" causality="parameter" variability="tunable" initial="exact" unit="N.m" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="a_d" valueReference="95" description="[1] Sinusoidal disturbance amplitude, x; [2] Sinusoidal disturbance amplitude, y (Case 2: 2); [3] Sinusoidal disturbance amplitude, z (Case 2: 3)" causality="parameter" variability="tunable" initial="exact" unit="N.m" start="1.0 1.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w_d" valueReference="98" description="[1] Sinusoidal disturbance frequency, x; [2] Sinusoidal disturbance frequency, y; [3] Sinusoidal disturbance frequency, z" causality="parameter" variability="tunable" initial="exact" unit="rad/s" start="0.1 0.2 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="a_I" valueReference="101" description="[1] Inertia variation amplitude, x (Case 2: 0.1); [2] Inertia variation amplitude, y (Case 2: 0.2); [3] Inertia variation amplitude, z (Case 2: 0.3)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w_I" valueReference="104" description="[1] Inertia variation frequency, x; [2] Inertia variation frequency, y; [3] Inertia variation frequency, z" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.1 0.2 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="eta1_0" valueReference="107" description="[1] Initial position north; [2] Initial position east; [3] Initial position down" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_0" valueReference="110" description="[1] Initial attitude quaternion xi1 (normalised at initialization); [2] Initial attitude quaternion xi2; [3] Initial attitude quaternion xi3; [4] Initial attitude quaternion eta (scalar)" causality="parameter" variability="fixed" initial="exact" start="0.0 0.0 0.0 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="nu1_0" valueReference="114" description="[1] Initial surge velocity; [2] Initial sway velocity; [3] Initial heave velocity" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nu2_0" valueReference="117" description="[1] Initial roll rate; [2] Initial pitch rate; [3] Initial yaw rate" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="delta_0" valueReference="120" description="[1] Initial gimbal angle 1; [2] Initial gimbal angle 2; [3] Initial gimbal angle 3; [4] Initial gimbal angle 4" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="h_max" valueReference="124" description="Longest internal RK4 step; each communication step is split into ceil(H/h_max) equal steps" causality="parameter" variability="tunable" initial="exact" unit="s" min="1e-7" max="1.0" start="0.001"/>
    <Float64 name="dead_zone" valueReference="125" description="Gimbal dead zone: |cmd| &lt;= dead_zone gives no rate, larger commands give cmd - sign(cmd)*dead_zone" causality="parameter" variability="tunable" initial="exact" unit="rad/s" displayUnit="deg/s" min="0.0" start="0.0"/>
    <Float64 name="effectiveness" valueReference="126" description="[1] Gimbal-rate effectiveness, gimbal 1: applied rate = effectiveness * clamp(dead-zoned cmd); [2] Gimbal-rate effectiveness, gimbal 2: applied rate = effectiveness * clamp(dead-zoned cmd); [3] Gimbal-rate effectiveness, gimbal 3: applied rate = effectiveness * clamp(dead-zoned cmd); [4] Gimbal-rate effectiveness, gimbal 4: applied rate = effectiveness * clamp(dead-zoned cmd)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="1.0 1.0 1.0 1.0">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="stuck" valueReference="130" description="[1] Gimbal 1 stuck: its applied rate is 0 whatever the command; [2] Gimbal 2 stuck: its applied rate is 0 whatever the command; [3] Gimbal 3 stuck: its applied rate is 0 whatever the command; [4] Gimbal 4 stuck: its applied rate is 0 whatever the command" causality="parameter" variability="tunable" initial="exact" start="false false false false">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="der(eta1)" valueReference="134" description="[1] d/dt of eta1[1]; [2] d/dt of eta1[2]; [3] d/dt of eta1[3]" causality="local" variability="continuous" initial="calculated" unit="m/s" derivative="8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(q)" valueReference="137" description="[1] d/dt of q[1]; [2] d/dt of q[2]; [3] d/dt of q[3]; [4] d/dt of q[4]" causality="local" variability="continuous" initial="calculated" unit="1/s" derivative="11">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="der(nu1)" valueReference="141" description="[1] d/dt of nu1[1]; [2] d/dt of nu1[2]; [3] d/dt of nu1[3]" causality="local" variability="continuous" initial="calculated" unit="m/s2" derivative="15">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(nu2)" valueReference="144" description="[1] d/dt of nu2[1]; [2] d/dt of nu2[2]; [3] d/dt of nu2[3]" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="18">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(delta)" valueReference="147" description="[1] d/dt of delta[1], the applied gimbal rate 1; [2] d/dt of delta[2], the applied gimbal rate 2; [3] d/dt of delta[3], the applied gimbal rate 3; [4] d/dt of delta[4], the applied gimbal rate 4" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="21">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="z" valueReference="152" description="Event indicators (Model Exchange): a state event is a change of sign of an element; the same values as fmi3GetEventIndicators" causality="local" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="25" dependencies="11" dependenciesKind="dependent"/>
    <Output valueReference="28" dependencies="21" dependenciesKind="dependent"/>
    <Output valueReference="31" dependencies="0 21" dependenciesKind="dependent dependent"/>
    <Output valueReference="34" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="41" dependencies="21" dependenciesKind="dependent"/>
    <Output valueReference="42" dependencies="11 18 21" dependenciesKind="dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="134" dependencies="11 15" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="137" dependencies="11 18" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="141" dependencies="0 4 5 11 15 18 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="144" dependencies="0 5 11 15 18 21" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="147" dependencies="0" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="8" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="11" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="15" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="18" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="21" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="25" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="28" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="31" dependencies="0 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="34" dependencies="0 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="38" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="41" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="42" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="134" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="137" dependencies="45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="141" dependencies="0 4 5 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="144" dependencies="0 5 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <InitialUnknown valueReference="147" dependencies="0 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 95 98 101 104 107 110 114 117 120 124 125 126 130"/>
    <EventIndicator valueReference="152"/>
  </ModelStructure>
</fmiModelDescription>
