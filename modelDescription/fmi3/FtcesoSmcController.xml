<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FtcesoSmcController" instantiationToken="{8e83016c-2ea3-f5ff-375c-65cc2cb1bf64}" description="Finite-time extended-state-observer sliding-mode attitude controller with anti-windup and constrained steering for a pyramid cluster of four single-gimbal CMGs" author="auv-cmg-fmu developers" version="0.1.0" copyright="auv-cmg-fmu developers" license="MIT OR Apache-2.0" generationTool="auv-cmg-fmu 0.1.0 (fmu-runtime)" generationDateAndTime="2026-12-13T00:00:00Z" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="FtcesoSmcController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: calls that return fmi2Error or fmi2Fatal, with the reason"/>
    <Category name="logStatusWarning" description="Warnings: calls that return fmi2Warning, with the reason"/>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialization, reset, termination, state save/restore"/>
    <Category name="logCalls" description="Every FMI function call with its arguments (verbose)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="122" description="Simulation time, the independent variable" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="q" valueReference="0" description="[1] Measured attitude quaternion xi1, body to earth, scalar last; [2] Measured attitude quaternion xi2, body to earth, scalar last; [3] Measured attitude quaternion xi3, body to earth, scalar last; [4] Measured attitude quaternion eta (scalar), body to earth, scalar last" causality="input" variability="continuous" start="0.0 0.0 0.0 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="nu1" valueReference="4" description="[1] Measured surge u (body frame); [2] Measured sway v (body frame); [3] Measured heave w (body frame)" causality="input" variability="continuous" unit="m/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="nu2" valueReference="7" description="[1] Measured roll rate p (body frame); [2] Measured pitch rate q (body frame); [3] Measured yaw rate r (body frame)" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0.0 0.0 0.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="delta" valueReference="10" description="[1] Measured gimbal angle 1; [2] Measured gimbal angle 2; [3] Measured gimbal angle 3; [4] Measured gimbal angle 4" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="delta_dot_cmd" valueReference="14" description="[1] Gimbal rate command 1: Theta theta' + k_n delta_n; [2] Gimbal rate command 2: Theta theta' + k_n delta_n; [3] Gimbal rate command 3: Theta theta' + k_n delta_n; [4] Gimbal rate command 4: Theta theta' + k_n delta_n" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="tau_d" valueReference="18" description="[1] Desired torque (25), body x; [2] Desired torque (25), body y; [3] Desired torque (25), body z" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_sat" valueReference="21" description="[1] Saturated desired torque (15), body x; [2] Saturated desired torque (15), body y; [3] Saturated desired torque (15), body z" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="s" valueReference="24" description="[1] Sliding variable S = nu_e + K1 xi_e (19), component 1; [2] Sliding variable S = nu_e + K1 xi_e (19), component 2; [3] Sliding variable S = nu_e + K1 xi_e (19), component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="s_hat" valueReference="27" description="[1] Observer estimate of S, component 1; [2] Observer estimate of S, component 2; [3] Observer estimate of S, component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="s_tilde" valueReference="30" description="[1] Observer error S - S_hat, component 1; [2] Observer error S - S_hat, component 2; [3] Observer error S - S_hat, component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="g_hat" valueReference="33" description="[1] Observer estimate of the lumped uncertainty G, component 1; [2] Observer estimate of the lumped uncertainty G, component 2; [3] Observer estimate of the lumped uncertainty G, component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="varpi" valueReference="36" description="[1] Anti-windup compensator state (24), component 1; [2] Anti-windup compensator state (24), component 2; [3] Anti-windup compensator state (24), component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="sf" valueReference="39" description="Switch function (28): 1 when ||G_hat|| &gt;= G_M, else 0" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="q_d" valueReference="40" description="[1] Desired attitude quaternion xi_d1; [2] Desired attitude quaternion xi_d2; [3] Desired attitude quaternion xi_d3; [4] Desired attitude quaternion eta_d (scalar)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="nu_d" valueReference="44" description="[1] Desired angular velocity, component 1; [2] Desired angular velocity, component 2; [3] Desired angular velocity, component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_e" valueReference="47" description="[1] Error quaternion q_d* (x) q, xi_e1; [2] Error quaternion q_d* (x) q, xi_e2; [3] Error quaternion q_d* (x) q, xi_e3; [4] Error quaternion q_d* (x) q, eta_e (scalar)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="nu_e" valueReference="51" description="[1] Angular-velocity error, component 1; [2] Angular-velocity error, component 2; [3] Angular-velocity error, component 3" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="delta_tau" valueReference="54" description="[1] Saturation error tau_sat - tau_d, body x; [2] Saturation error tau_sat - tau_d, body y; [3] Saturation error tau_sat - tau_d, body z" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="sing_measure" valueReference="57" description="Steering singular measure det(C Theta) (4.35 at delta = 0, 0 on the workspace boundary)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="constraint_err" valueReference="58" description="Gimbal constraint error d1 - d2 + d3 - d4 (driven to 0 by null motion)" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg"/>
    <Boolean name="singular" valueReference="59" description="True while the singularity-robust (damped) inverse is in use (|det(C Theta)| &lt; sing_eps)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="K1" valueReference="60" description="[1] Sliding-surface gain K1 = diag(K1), x; [2] Sliding-surface gain K1 = diag(K1), y; [3] Sliding-surface gain K1 = diag(K1), z" causality="parameter" variability="tunable" initial="exact" start="5.0 1.0 1.0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="k1" valueReference="63" description="Reaching-law gain on S (26); the proof needs k1 &gt; 1/2" causality="parameter" variability="tunable" initial="exact" start="5.0"/>
    <Float64 name="k2" valueReference="64" description="Reaching-law gain on sign(S) while sf = 0 (26); the proof needs k2 &gt;= G_M" causality="parameter" variability="tunable" initial="exact" start="0.5"/>
    <Float64 name="k3" valueReference="65" description="Reaching-law gain on sig^c(S) (26)" causality="parameter" variability="tunable" initial="exact" start="0.5"/>
    <Float64 name="k4" valueReference="66" description="Anti-windup feedback gain in the desired torque (25)" causality="parameter" variability="tunable" initial="exact" start="1.0"/>
    <Float64 name="g1" valueReference="67" description="FTCESO gain gamma1 (22), &gt; 1" causality="parameter" variability="tunable" initial="exact" start="60.0"/>
    <Float64 name="g2" valueReference="68" description="FTCESO gain gamma2 (22), &gt; 1" causality="parameter" variability="tunable" initial="exact" start="5.0"/>
    <Float64 name="g3" valueReference="69" description="FTCESO gain gamma3 (22), &gt; 1" causality="parameter" variability="tunable" initial="exact" start="300.0"/>
    <Float64 name="g4" valueReference="70" description="FTCESO gain gamma4 (22), &gt; 1" causality="parameter" variability="tunable" initial="exact" start="5.0"/>
    <Float64 name="a1" valueReference="71" description="FTCESO exponent alpha1 in (0.5, 1); alpha2 = 2 a1 - 1, beta1 = 1/a1, beta2 = 2 beta1 - 1" causality="parameter" variability="tunable" initial="exact" min="0.5" max="1.0" start="0.7"/>
    <Float64 name="l1" valueReference="72" description="sgmf slope lambda1 &gt; 0 (23)" causality="parameter" variability="tunable" initial="exact" min="0.0" start="60.0"/>
    <Float64 name="l2" valueReference="73" description="sgmf band lambda2 &gt; 0 (23)" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.1"/>
    <Float64 name="c" valueReference="74" description="Power c in (0, 1) of (24) and (26)" causality="parameter" variability="tunable" initial="exact" min="0.0" max="1.0" start="0.6"/>
    <Float64 name="c1" valueReference="75" description="Anti-windup gain c1 (24); the proof needs c1 &gt; 1/2 + k4^2/2" causality="parameter" variability="tunable" initial="exact" start="2.0"/>
    <Float64 name="c2" valueReference="76" description="Anti-windup gain c2 (24)" causality="parameter" variability="tunable" initial="exact" start="0.5"/>
    <Float64 name="w_bar" valueReference="77" description="Anti-windup dead-zone radius (24)" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.01"/>
    <Float64 name="sigma" valueReference="78" description="Robust-term amplitude sigma (27)" causality="parameter" variability="tunable" initial="exact" start="1.5"/>
    <Float64 name="rho" valueReference="79" description="Robust-term smoothing rho &gt; 0 (27)" causality="parameter" variability="tunable" initial="exact" min="1e-12" start="0.05"/>
    <Float64 name="G_M" valueReference="80" description="Switch threshold G_M on ||G_hat|| (28)" causality="parameter" variability="tunable" initial="exact" start="0.5"/>
    <Float64 name="phi" valueReference="81" description="Boundary layer of the reaching law's switching term: k2 sat(S/phi) instead of k2 sign(S); 0 is the paper's sign(S)" causality="parameter" variability="tunable" initial="exact" unit="rad/s" min="0.0" start="0.001"/>
    <Float64 name="G_M_hyst" valueReference="82" description="Hysteresis of the switch (28): sf turns on at ||G_hat|| &gt;= G_M, off below G_M - G_M_hyst; 0 is the paper's switch" causality="parameter" variability="tunable" initial="exact" unit="rad/s2" min="0.0" start="0.05"/>
    <Float64 name="lambda" valueReference="83" description="Null-motion gain lambda (31)" causality="parameter" variability="tunable" initial="exact" start="2.0"/>
    <Float64 name="tau_max" valueReference="84" description="Torque bound per axis (15)" causality="parameter" variability="tunable" initial="exact" unit="N.m" min="0.0" start="100.0"/>
    <Float64 name="J0" valueReference="85" description="Angular momentum of each gyro, must equal the plant's J0" causality="parameter" variability="tunable" initial="exact" unit="N.m.s" min="1e-9" start="300.0"/>
    <Float64 name="beta" valueReference="86" description="Pyramid skew angle, acos(1/sqrt 3)" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.9553166181245092"/>
    <Float64 name="sing_eps" valueReference="87" description="Singularity threshold on |det(C Theta)| below which the damped inverse is used" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.435464843161454"/>
    <Float64 name="sing_mu0" valueReference="88" description="Damping of the singularity-robust inverse at det(C Theta) = 0" causality="parameter" variability="tunable" initial="exact" min="0.0" start="0.01"/>
    <Float64 name="nom.m" valueReference="89" description="Nominal mass (restoring moment m g h)" causality="parameter" variability="tunable" initial="exact" unit="kg" min="0.0" start="24.384"/>
    <Float64 name="nom.Ix" valueReference="90" description="Nominal rigid-body roll inertia" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" start="0.1416"/>
    <Float64 name="nom.Iy" valueReference="91" description="Nominal rigid-body pitch inertia" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" start="2.7600000000000002"/>
    <Float64 name="nom.Iz" valueReference="92" description="Nominal rigid-body yaw inertia" causality="parameter" variability="tunable" initial="exact" unit="kg.m2" start="2.7600000000000002"/>
    <Float64 name="nom.h_meta" valueReference="93" description="Nominal metacentric height (the 0.8 sits in nom.m)" causality="parameter" variability="tunable" initial="exact" unit="m" start="0.02"/>
    <Float64 name="nom.g" valueReference="94" description="Gravitational acceleration" causality="parameter" variability="tunable" initial="exact" unit="m/s2" start="9.8"/>
    <Float64 name="nom.K_pd" valueReference="95" description="Nominal roll added inertia K_p-dot, folded into I0 (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-0.05632000000000001"/>
    <Float64 name="nom.M_qd" valueReference="96" description="Nominal pitch added inertia M_q-dot, folded into I0 (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-3.904"/>
    <Float64 name="nom.N_rd" valueReference="97" description="Nominal yaw added inertia N_r-dot, folded into I0 (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-3.904"/>
    <Float64 name="nom.K_pp" valueReference="98" description="Nominal K_p|p| (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-0.10400000000000001"/>
    <Float64 name="nom.M_ww" valueReference="99" description="Nominal M_w|w| (kg)" causality="parameter" variability="tunable" initial="exact" start="2.5440000000000005"/>
    <Float64 name="nom.M_qq" valueReference="100" description="Nominal M_q|q| (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-150.4"/>
    <Float64 name="nom.M_uq" valueReference="101" description="Nominal M_uq (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.6"/>
    <Float64 name="nom.M_vp" valueReference="102" description="Nominal M_vp (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.544"/>
    <Float64 name="nom.M_rp" valueReference="103" description="Nominal M_rp (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="3.8880000000000003"/>
    <Float64 name="nom.N_uv" valueReference="104" description="Nominal N_uv (kg)" causality="parameter" variability="tunable" initial="exact" start="-19.200000000000003"/>
    <Float64 name="nom.N_vv" valueReference="105" description="Nominal N_v|v| (kg)" causality="parameter" variability="tunable" initial="exact" start="-2.5440000000000005"/>
    <Float64 name="nom.N_rr" valueReference="106" description="Nominal N_r|r| (kg.m2)" causality="parameter" variability="tunable" initial="exact" start="-75.2"/>
    <Float64 name="nom.N_wp" valueReference="107" description="Nominal N_wp (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.544"/>
    <Float64 name="nom.N_ur" valueReference="108" description="Nominal N_ur (kg.m)" causality="parameter" variability="tunable" initial="exact" start="-1.6"/>
    <Float64 name="q_d0" valueReference="109" description="[1] Desired attitude at t0, xi_d1 (normalised at initialization); [2] Desired attitude at t0, xi_d2; [3] Desired attitude at t0, xi_d3; [4] Desired attitude at t0, eta_d (scalar)" causality="parameter" variability="fixed" initial="exact" start="0.3 0.2 0.5 -0.7874">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="a_r" valueReference="113" description="[1] Reference rate amplitude, x; [2] Reference rate amplitude, y; [3] Reference rate amplitude, z" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.1 0.2 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="w_r" valueReference="116" description="[1] Reference rate frequency, x (Case 2: pi/20); [2] Reference rate frequency, y (Case 2: pi/20); [3] Reference rate frequency, z (Case 2: pi/20)" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.2 0.3 0.4">
      <Dimension start="3"/>
    </Float64>
    <Boolean name="observer_uses_tau_sat" valueReference="119" description="Feed the observer tau_sat instead of the paper's tau_d" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="exact_error_kinematics" valueReference="120" description="Use the exact body-frame error nu_e = nu2 - R(q_e)^T nu_d instead of the paper's nu2 - nu_d" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="h_int" valueReference="121" description="Longest internal RK4 step of the controller's states" causality="parameter" variability="tunable" initial="exact" unit="s" min="1e-7" max="1.0" start="0.001"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="14" dependencies="0 4 7 10" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="18" dependencies="0 4 7 10" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="21" dependencies="0 4 7 10" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="24" dependencies="0 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="30" dependencies="0 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="47" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="51" dependencies="0 7" dependenciesKind="dependent dependent"/>
    <Output valueReference="54" dependencies="0 4 7 10" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="57" dependencies="10" dependenciesKind="dependent"/>
    <Output valueReference="58" dependencies="10" dependenciesKind="dependent"/>
    <Output valueReference="59" dependencies="10" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="14" dependencies="0 4 7 10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="18" dependencies="0 4 7 10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="21" dependencies="0 4 7 10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="24" dependencies="0 7 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="27" dependencies="0 7 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="30" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="33" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="36" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="39" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="40" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="44" dependencies="60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="47" dependencies="0 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="51" dependencies="0 7 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="54" dependencies="0 4 7 10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="57" dependencies="10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="58" dependencies="10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
    <InitialUnknown valueReference="59" dependencies="10 60 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 113 116 119 120 121"/>
  </ModelStructure>
</fmiModelDescription>
