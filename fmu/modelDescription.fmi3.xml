<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->
<fmiModelDescription fmiVersion="3.0" modelName="avalanche_simsol" instantiationToken="{c59047e7-1c22-120f-5442-0353aa4f515e}" description="Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction" author="The avalanche-simsol developers" version="0.1.0" copyright="Copyright (c) 2026 The avalanche-simsol developers" license="MIT OR Apache-2.0" generationTool="avalanche-fmu 0.1.0" generationDateAndTime="2026-12-22T00:00:00Z" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="avalanche_simsol" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <!-- Events are located inside fmi3DoStep: no Event Mode (hasEventMode="false", so eventModeUsed must be fmi3False), and no early return (mightReturnEarlyFromDoStep="false"). -->
  <CoSimulation modelIdentifier="avalanche_simsol" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad:deg" unit="rad" displayUnit="deg"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="Pa" unit="Pa"/>
    <Float64Type name="m3/s" unit="m3/s"/>
    <Float64Type name="m3" unit="m3"/>
    <Float64Type name="1/s" unit="1/s"/>
    <EnumerationType name="Method">
      <Item name="rk4" value="1"/>
      <Item name="dopri5" value="2"/>
      <Item name="dop853" value="3"/>
      <Item name="rodas4" value="4"/>
      <Item name="auto" value="5"/>
    </EnumerationType>
    <EnumerationType name="Mode">
      <Item name="rest" value="1" description="released, not moving (slope too gentle to start)"/>
      <Item name="extend" value="2" description="moving, extending (active pressure)"/>
      <Item name="contract" value="3" description="moving, contracting (passive pressure)"/>
      <Item name="stick" value="4" description="moving, rigid along this axis"/>
      <Item name="deposited" value="5" description="stopped after moving, held by static friction"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi3Error or fmi3Fatal, with the reason (on unless switched off)"/>
    <Category name="logStatusWarning" description="calls that return fmi3Discard, with the reason"/>
    <Category name="logEvents" description="model events: start from rest, series hand-over, mode switches, deposit, with their times"/>
    <Category name="logValidity" description="validity warnings: the similarity assumptions (docs/model.md section 7) fail, the run goes on"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-8" stepSize="0.5"/>
  <ModelVariables>
    <!-- index 1, value reference 0 -->
    <Float64 name="release_semi_length" valueReference="0" description="L_x: down-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.001" max="10000000.0" start="100.0"/>
    <!-- index 2, value reference 1 -->
    <Float64 name="release_semi_width" valueReference="1" description="L_y: cross-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.001" max="10000000.0" start="100.0"/>
    <!-- index 3, value reference 2 -->
    <Float64 name="release_height" valueReference="2" description="H: height of the pile at its centre at release" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="1e-6" max="1000000.0" start="10.0"/>
    <!-- index 4, value reference 3 -->
    <Float64 name="gravity" valueReference="3" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0.001" max="1000.0" start="9.81"/>
    <!-- index 5, value reference 4 -->
    <Float64 name="internal_friction" valueReference="4" description="internal friction angle phi (the mean bed friction must not exceed it)" causality="parameter" variability="fixed" initial="exact" declaredType="rad:deg" min="0.0" max="1.5533430342749532" start="0.6108652381980153"/>
    <!-- index 6, value reference 5 -->
    <Float64 name="initial_speed" valueReference="5" description="initial down-slope speed of the centre of mass" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.0" max="100000.0" start="0.0"/>
    <!-- index 7, value reference 6 -->
    <Enumeration name="method" valueReference="6" description="integration method" causality="parameter" variability="fixed" initial="exact" declaredType="Method" min="1" max="5" start="2"/>
    <!-- index 8, value reference 7 -->
    <Float64 name="rtol" valueReference="7" description="relative tolerance of the adaptive integrators (and of rk4's step check)" causality="parameter" variability="fixed" initial="exact" min="1e-13" max="0.1" start="1e-8"/>
    <!-- index 9, value reference 8 -->
    <Float64 name="atol" valueReference="8" description="absolute tolerance of the integrators on the dimensionless state" causality="parameter" variability="fixed" initial="exact" min="1e-20" max="0.1" start="1e-10"/>
    <!-- index 10, value reference 9 -->
    <Int32 name="max_steps" valueReference="9" description="most integrator steps a run (the FMU: one fmi2DoStep) may take before it stops with an error" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000000" start="1000000"/>
    <!-- index 11, value reference 10 -->
    <Float64 name="slope" valueReference="10" description="slope angle zeta of the plane" causality="input" variability="continuous" declaredType="rad:deg" min="0.0" max="1.5533430342749532" start="0.6981317007977318"/>
    <!-- index 12, value reference 11 -->
    <Float64 name="bed_friction_front" valueReference="11" description="bed friction angle at the front of the pile" causality="input" variability="continuous" declaredType="rad:deg" min="0.0" max="1.5533430342749532" start="0.6108652381980153"/>
    <!-- index 13, value reference 12 -->
    <Float64 name="bed_friction_rear" valueReference="12" description="bed friction angle at the rear of the pile" causality="input" variability="continuous" declaredType="rad:deg" min="0.0" max="1.5533430342749532" start="0.4363323129985824"/>
    <!-- index 14, value reference 13 -->
    <Float64 name="voellmy_xi" valueReference="13" description="Voellmy drag coefficient xi (inf: no drag)" causality="input" variability="continuous" declaredType="m/s2" min="0.001" start="1000.0"/>
    <!-- index 15, value reference 14 -->
    <Float64 name="density_kg_per_m3" valueReference="14" description="flow density for the dynamic pressure rho |u|^2" causality="parameter" variability="fixed" initial="exact" declaredType="kg/m3" min="1.0" max="20000.0" start="200.0"/>
    <!-- index 16, value reference 15 -->
    <Int32 name="probe_count" valueReference="15" description="how many of the probe slots are in use (probes 0 .. probe_count - 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="4" start="0"/>
    <!-- index 17, value reference 16 -->
    <Float64 name="probe_0_x_m" valueReference="16" description="down-slope position from the release centre of probe 0" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 18, value reference 17 -->
    <Float64 name="probe_0_y_m" valueReference="17" description="cross-slope position from the release centre of probe 0" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 19, value reference 18 -->
    <Float64 name="probe_1_x_m" valueReference="18" description="down-slope position from the release centre of probe 1" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 20, value reference 19 -->
    <Float64 name="probe_1_y_m" valueReference="19" description="cross-slope position from the release centre of probe 1" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 21, value reference 20 -->
    <Float64 name="probe_2_x_m" valueReference="20" description="down-slope position from the release centre of probe 2" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 22, value reference 21 -->
    <Float64 name="probe_2_y_m" valueReference="21" description="cross-slope position from the release centre of probe 2" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 23, value reference 22 -->
    <Float64 name="probe_3_x_m" valueReference="22" description="down-slope position from the release centre of probe 3" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 24, value reference 23 -->
    <Float64 name="probe_3_y_m" valueReference="23" description="cross-slope position from the release centre of probe 3" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 25, value reference 24 -->
    <Int32 name="section_count" valueReference="24" description="how many of the section slots are in use (sections 0 .. section_count - 1)" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="0"/>
    <!-- index 26, value reference 25 -->
    <Float64 name="section_0_x_m" valueReference="25" description="down-slope position from the release centre of section 0" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 27, value reference 26 -->
    <Float64 name="section_1_x_m" valueReference="26" description="down-slope position from the release centre of section 1" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    <!-- index 28, value reference 27 -->
    <Float64 name="time" valueReference="27" description="time since release" causality="independent" variability="continuous" declaredType="s"/>
    <!-- index 29, value reference 28 -->
    <Float64 name="x_c" valueReference="28" description="centre-of-mass position down-slope" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 30, value reference 29 -->
    <Float64 name="u_c" valueReference="29" description="centre-of-mass speed down-slope" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 31, value reference 30 -->
    <Float64 name="semi_length" valueReference="30" description="down-slope semi-axis g L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 32, value reference 31 -->
    <Float64 name="semi_length_rate" valueReference="31" description="rate of the down-slope semi-axis" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 33, value reference 32 -->
    <Float64 name="semi_width" valueReference="32" description="cross-slope semi-axis f L_y" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 34, value reference 33 -->
    <Float64 name="semi_width_rate" valueReference="33" description="rate of the cross-slope semi-axis" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 35, value reference 34 -->
    <Float64 name="front" valueReference="34" description="front position (x_c + g) L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 36, value reference 35 -->
    <Float64 name="rear" valueReference="35" description="rear position (x_c - g) L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 37, value reference 36 -->
    <Float64 name="front_speed" valueReference="36" description="front speed (u_c + g')" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 38, value reference 37 -->
    <Float64 name="rear_speed" valueReference="37" description="rear speed (u_c - g')" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 39, value reference 38 -->
    <Float64 name="peak_depth" valueReference="38" description="depth at the centre H/(g f)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 40, value reference 39 -->
    <Float64 name="footprint_area" valueReference="39" description="area of the elliptic footprint pi g f L_x L_y" causality="output" variability="continuous" initial="calculated" declaredType="m2"/>
    <!-- index 41, value reference 40 -->
    <Float64 name="t" valueReference="40" description="dimensionless time t/sqrt(L_x/g)" causality="output" variability="continuous" initial="calculated"/>
    <!-- index 42, value reference 41 -->
    <Float64 name="x_c_dimless" valueReference="41" description="dimensionless centre position" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 43, value reference 42 -->
    <Float64 name="u_c_dimless" valueReference="42" description="dimensionless centre speed" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 44, value reference 43 -->
    <Float64 name="g" valueReference="43" description="dimensionless down-slope semi-axis" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 45, value reference 44 -->
    <Float64 name="g_dot" valueReference="44" description="rate of g" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 46, value reference 45 -->
    <Float64 name="f" valueReference="45" description="dimensionless cross-slope semi-axis" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 47, value reference 46 -->
    <Float64 name="f_dot" valueReference="46" description="rate of f" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 48, value reference 47 -->
    <Enumeration name="mode" valueReference="47" description="down-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <!-- index 49, value reference 48 -->
    <Enumeration name="mode_y" valueReference="48" description="cross-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <!-- index 50, value reference 49 -->
    <Boolean name="moving" valueReference="49" description="the pile moves" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 51, value reference 50 -->
    <Boolean name="valid" valueReference="50" description="the similarity assumptions hold now (docs/model.md section 7)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 52, value reference 51 -->
    <Int32 name="events" valueReference="51" description="number of events so far (starts, switches, deposits)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 53, value reference 52 -->
    <Float64 name="probe_0_depth" valueReference="52" description="depth at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 54, value reference 53 -->
    <Float64 name="probe_0_u" valueReference="53" description="down-slope velocity at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 55, value reference 54 -->
    <Float64 name="probe_0_v" valueReference="54" description="cross-slope velocity at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 56, value reference 55 -->
    <Float64 name="probe_0_speed" valueReference="55" description="flow speed |u| at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 57, value reference 56 -->
    <Float64 name="probe_0_pressure" valueReference="56" description="dynamic pressure rho |u|^2 at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="Pa"/>
    <!-- index 58, value reference 57 -->
    <Boolean name="probe_0_arrived" valueReference="57" description="the margin has reached probe 0 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 59, value reference 58 -->
    <Float64 name="probe_0_arrival_time" valueReference="58" description="time the margin reached probe 0 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="s"/>
    <!-- index 60, value reference 59 -->
    <Float64 name="probe_1_depth" valueReference="59" description="depth at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 61, value reference 60 -->
    <Float64 name="probe_1_u" valueReference="60" description="down-slope velocity at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 62, value reference 61 -->
    <Float64 name="probe_1_v" valueReference="61" description="cross-slope velocity at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 63, value reference 62 -->
    <Float64 name="probe_1_speed" valueReference="62" description="flow speed |u| at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 64, value reference 63 -->
    <Float64 name="probe_1_pressure" valueReference="63" description="dynamic pressure rho |u|^2 at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="Pa"/>
    <!-- index 65, value reference 64 -->
    <Boolean name="probe_1_arrived" valueReference="64" description="the margin has reached probe 1 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 66, value reference 65 -->
    <Float64 name="probe_1_arrival_time" valueReference="65" description="time the margin reached probe 1 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="s"/>
    <!-- index 67, value reference 66 -->
    <Float64 name="probe_2_depth" valueReference="66" description="depth at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 68, value reference 67 -->
    <Float64 name="probe_2_u" valueReference="67" description="down-slope velocity at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 69, value reference 68 -->
    <Float64 name="probe_2_v" valueReference="68" description="cross-slope velocity at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 70, value reference 69 -->
    <Float64 name="probe_2_speed" valueReference="69" description="flow speed |u| at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 71, value reference 70 -->
    <Float64 name="probe_2_pressure" valueReference="70" description="dynamic pressure rho |u|^2 at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="Pa"/>
    <!-- index 72, value reference 71 -->
    <Boolean name="probe_2_arrived" valueReference="71" description="the margin has reached probe 2 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 73, value reference 72 -->
    <Float64 name="probe_2_arrival_time" valueReference="72" description="time the margin reached probe 2 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="s"/>
    <!-- index 74, value reference 73 -->
    <Float64 name="probe_3_depth" valueReference="73" description="depth at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 75, value reference 74 -->
    <Float64 name="probe_3_u" valueReference="74" description="down-slope velocity at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 76, value reference 75 -->
    <Float64 name="probe_3_v" valueReference="75" description="cross-slope velocity at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 77, value reference 76 -->
    <Float64 name="probe_3_speed" valueReference="76" description="flow speed |u| at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 78, value reference 77 -->
    <Float64 name="probe_3_pressure" valueReference="77" description="dynamic pressure rho |u|^2 at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="Pa"/>
    <!-- index 79, value reference 78 -->
    <Boolean name="probe_3_arrived" valueReference="78" description="the margin has reached probe 3 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 80, value reference 79 -->
    <Float64 name="probe_3_arrival_time" valueReference="79" description="time the margin reached probe 3 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="s"/>
    <!-- index 81, value reference 80 -->
    <Float64 name="section_0_flux" valueReference="80" description="volume flux through section 0 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m3/s"/>
    <!-- index 82, value reference 81 -->
    <Float64 name="section_0_volume" valueReference="81" description="volume passed since the start through section 0 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m3"/>
    <!-- index 83, value reference 82 -->
    <Float64 name="section_1_flux" valueReference="82" description="volume flux through section 1 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m3/s"/>
    <!-- index 84, value reference 83 -->
    <Float64 name="section_1_volume" valueReference="83" description="volume passed since the start through section 1 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated" declaredType="m3"/>
    <!-- index 85, value reference 84 -->
    <Float64 name="der(x_c_dimless)" valueReference="84" description="rate of the dimensionless centre position" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="41"/>
    <!-- index 86, value reference 85 -->
    <Float64 name="der(u_c_dimless)" valueReference="85" description="rate of the dimensionless centre speed" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="42"/>
    <!-- index 87, value reference 86 -->
    <Float64 name="der(g)" valueReference="86" description="rate of g" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="43"/>
    <!-- index 88, value reference 87 -->
    <Float64 name="der(g_dot)" valueReference="87" description="rate of g_dot" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="44"/>
    <!-- index 89, value reference 88 -->
    <Float64 name="der(f)" valueReference="88" description="rate of f" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="45"/>
    <!-- index 90, value reference 89 -->
    <Float64 name="der(f_dot)" valueReference="89" description="rate of f_dot" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="46"/>
    <!-- index 91, value reference 90 -->
    <Float64 name="indicator_x" valueReference="90" description="down-slope switch: g_dot (extend), -g_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 92, value reference 91 -->
    <Float64 name="indicator_y" valueReference="91" description="cross-slope switch: f_dot (extend), -f_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 93, value reference 92 -->
    <Float64 name="indicator_motion" valueReference="92" description="moving: u_c - 1e-9 where static friction can hold the pile (the stop), else 1; at rest or deposited: -(A - C), the start" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 94, value reference 93 -->
    <Float64 name="indicator_rear" valueReference="93" description="moving: the rear's speed u_c - g_dot (docs/model.md section 7); else 1" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 95, value reference 94 -->
    <Float64 name="indicator_arrival_0" valueReference="94" description="arrival at probe 0: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 96, value reference 95 -->
    <Float64 name="indicator_arrival_1" valueReference="95" description="arrival at probe 1: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 97, value reference 96 -->
    <Float64 name="indicator_arrival_2" valueReference="96" description="arrival at probe 2: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 98, value reference 97 -->
    <Float64 name="indicator_arrival_3" valueReference="97" description="arrival at probe 3: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="28" dependencies="41"/>
    <Output valueReference="29" dependencies="42"/>
    <Output valueReference="30" dependencies="43"/>
    <Output valueReference="31" dependencies="44"/>
    <Output valueReference="32" dependencies="45"/>
    <Output valueReference="33" dependencies="46"/>
    <Output valueReference="34" dependencies="41 43"/>
    <Output valueReference="35" dependencies="41 43"/>
    <Output valueReference="36" dependencies="42 44"/>
    <Output valueReference="37" dependencies="42 44"/>
    <Output valueReference="38" dependencies="43 45"/>
    <Output valueReference="39" dependencies="43 45"/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies="41"/>
    <Output valueReference="42" dependencies="42"/>
    <Output valueReference="43" dependencies="43"/>
    <Output valueReference="44" dependencies="44"/>
    <Output valueReference="45" dependencies="45"/>
    <Output valueReference="46" dependencies="46"/>
    <Output valueReference="47" dependencies=""/>
    <Output valueReference="48" dependencies=""/>
    <Output valueReference="49" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies="41 43 45"/>
    <Output valueReference="53" dependencies="41 42 43 44"/>
    <Output valueReference="54" dependencies="45 46"/>
    <Output valueReference="55" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="56" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies="41 43 45"/>
    <Output valueReference="60" dependencies="41 42 43 44"/>
    <Output valueReference="61" dependencies="45 46"/>
    <Output valueReference="62" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="63" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="64" dependencies=""/>
    <Output valueReference="65" dependencies=""/>
    <Output valueReference="66" dependencies="41 43 45"/>
    <Output valueReference="67" dependencies="41 42 43 44"/>
    <Output valueReference="68" dependencies="45 46"/>
    <Output valueReference="69" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="70" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="71" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies="41 43 45"/>
    <Output valueReference="74" dependencies="41 42 43 44"/>
    <Output valueReference="75" dependencies="45 46"/>
    <Output valueReference="76" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="77" dependencies="41 42 43 44 45 46"/>
    <Output valueReference="78" dependencies=""/>
    <Output valueReference="79" dependencies=""/>
    <Output valueReference="80" dependencies="41 42 43 44"/>
    <Output valueReference="81" dependencies="41 43"/>
    <Output valueReference="82" dependencies="41 42 43 44"/>
    <Output valueReference="83" dependencies="41 43"/>
    <ContinuousStateDerivative valueReference="84" dependencies="42"/>
    <ContinuousStateDerivative valueReference="85" dependencies="10 11 12 13 42 43 45"/>
    <ContinuousStateDerivative valueReference="86" dependencies="44"/>
    <ContinuousStateDerivative valueReference="87" dependencies="10 11 12 13 42 43 44 45"/>
    <ContinuousStateDerivative valueReference="88" dependencies="46"/>
    <ContinuousStateDerivative valueReference="89" dependencies="10 11 12 13 42 43 45 46"/>
    <InitialUnknown valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="29" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="30" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="31" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="32" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="33" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="34" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="38" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="47" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="48" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="53" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="54" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="55" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="56" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="57" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="58" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="59" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="60" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="61" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="62" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="63" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="64" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="65" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="66" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="67" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="68" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="69" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="70" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="71" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="72" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="73" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="74" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="75" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="76" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="77" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="78" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="79" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="80" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="81" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="82" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="83" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="84" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="85" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="86" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="87" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="88" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <InitialUnknown valueReference="89" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26"/>
    <EventIndicator valueReference="90"/>
    <EventIndicator valueReference="91"/>
    <EventIndicator valueReference="92"/>
    <EventIndicator valueReference="93"/>
    <EventIndicator valueReference="94"/>
    <EventIndicator valueReference="95"/>
    <EventIndicator valueReference="96"/>
    <EventIndicator valueReference="97"/>
  </ModelStructure>
</fmiModelDescription>
