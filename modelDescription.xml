<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->
<fmiModelDescription fmiVersion="2.0" modelName="avalanche_simsol" guid="{f324d34a-aa8b-8d75-1473-5c2c65c849e0}" description="Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction" author="The avalanche-simsol developers" version="0.1.0" copyright="Copyright (c) 2026 The avalanche-simsol developers" license="MIT OR Apache-2.0" generationTool="avalanche-fmu 0.1.0" generationDateAndTime="2026-12-22T00:00:00Z" variableNamingConvention="flat" numberOfEventIndicators="8">
  <ModelExchange modelIdentifier="avalanche_simsol" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="avalanche_simsol" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Method">
      <Enumeration>
        <Item name="rk4" value="1"/>
        <Item name="dopri5" value="2"/>
        <Item name="dop853" value="3"/>
        <Item name="rodas4" value="4"/>
        <Item name="auto" value="5"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="rest" value="1" description="released, not moving (slope too gentle to start)"/>
        <Item name="extend" value="2" description="moving, extending (active pressure)"/>
        <Item name="contract" value="3" description="moving, contracting (passive pressure)"/>
        <Item name="stick" value="4" description="moving, rigid along this axis"/>
        <Item name="deposited" value="5" description="stopped after moving, held by static friction"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, with the reason (on unless switched off)"/>
    <Category name="logStatusWarning" description="calls that return fmi2Discard, with the reason"/>
    <Category name="logEvents" description="model events: start from rest, series hand-over, mode switches, deposit, with their times"/>
    <Category name="logValidity" description="validity warnings: the similarity assumptions (docs/model.md section 7) fail, the run goes on"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-8" stepSize="0.5"/>
  <ModelVariables>
    <!-- index 1, value reference 0 -->
    <ScalarVariable name="release_semi_length" valueReference="0" description="L_x: down-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="10000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 2, value reference 1 -->
    <ScalarVariable name="release_semi_width" valueReference="1" description="L_y: cross-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="10000000.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 3, value reference 2 -->
    <ScalarVariable name="release_height" valueReference="2" description="H: height of the pile at its centre at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-6" max="1000000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 4, value reference 3 -->
    <ScalarVariable name="gravity" valueReference="3" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.001" max="1000.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 5, value reference 4 -->
    <ScalarVariable name="internal_friction" valueReference="4" description="internal friction angle phi (the mean bed friction must not exceed it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5533430342749532" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 6, value reference 5 -->
    <ScalarVariable name="initial_speed" valueReference="5" description="initial down-slope speed of the centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" max="100000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 7, value reference 6 -->
    <ScalarVariable name="method" valueReference="6" description="integration method" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Method" min="1" max="5" start="2"/>
    </ScalarVariable>
    <!-- index 8, value reference 7 -->
    <ScalarVariable name="rtol" valueReference="7" description="relative tolerance of the adaptive integrators (and of rk4's step check)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-13" max="0.1" start="1e-8"/>
    </ScalarVariable>
    <!-- index 9, value reference 8 -->
    <ScalarVariable name="atol" valueReference="8" description="absolute tolerance of the integrators on the dimensionless state" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-20" max="0.1" start="1e-10"/>
    </ScalarVariable>
    <!-- index 10, value reference 9 -->
    <ScalarVariable name="max_steps" valueReference="9" description="most integrator steps a run (the FMU: one fmi2DoStep) may take before it stops with an error" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000000000" start="1000000"/>
    </ScalarVariable>
    <!-- index 11, value reference 10 -->
    <ScalarVariable name="slope" valueReference="10" description="slope angle zeta of the plane" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5533430342749532" start="0.6981317007977318"/>
    </ScalarVariable>
    <!-- index 12, value reference 11 -->
    <ScalarVariable name="bed_friction_front" valueReference="11" description="bed friction angle at the front of the pile" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5533430342749532" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 13, value reference 12 -->
    <ScalarVariable name="bed_friction_rear" valueReference="12" description="bed friction angle at the rear of the pile" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5533430342749532" start="0.4363323129985824"/>
    </ScalarVariable>
    <!-- index 14, value reference 13 -->
    <ScalarVariable name="voellmy_xi" valueReference="13" description="Voellmy drag coefficient xi (inf: no drag)" causality="input" variability="continuous">
      <Real unit="m/s2" min="0.001" start="1000.0"/>
    </ScalarVariable>
    <!-- index 15, value reference 14 -->
    <ScalarVariable name="density_kg_per_m3" valueReference="14" description="flow density for the dynamic pressure rho |u|^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="1.0" max="20000.0" start="200.0"/>
    </ScalarVariable>
    <!-- index 16, value reference 15 -->
    <ScalarVariable name="probe_count" valueReference="15" description="how many of the probe slots are in use (probes 0 .. probe_count - 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="4" start="0"/>
    </ScalarVariable>
    <!-- index 17, value reference 16 -->
    <ScalarVariable name="probe_0_x_m" valueReference="16" description="down-slope position from the release centre of probe 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 18, value reference 17 -->
    <ScalarVariable name="probe_0_y_m" valueReference="17" description="cross-slope position from the release centre of probe 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 19, value reference 18 -->
    <ScalarVariable name="probe_1_x_m" valueReference="18" description="down-slope position from the release centre of probe 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 20, value reference 19 -->
    <ScalarVariable name="probe_1_y_m" valueReference="19" description="cross-slope position from the release centre of probe 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 21, value reference 20 -->
    <ScalarVariable name="probe_2_x_m" valueReference="20" description="down-slope position from the release centre of probe 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 22, value reference 21 -->
    <ScalarVariable name="probe_2_y_m" valueReference="21" description="cross-slope position from the release centre of probe 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 23, value reference 22 -->
    <ScalarVariable name="probe_3_x_m" valueReference="22" description="down-slope position from the release centre of probe 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 24, value reference 23 -->
    <ScalarVariable name="probe_3_y_m" valueReference="23" description="cross-slope position from the release centre of probe 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 25, value reference 24 -->
    <ScalarVariable name="section_count" valueReference="24" description="how many of the section slots are in use (sections 0 .. section_count - 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 26, value reference 25 -->
    <ScalarVariable name="section_0_x_m" valueReference="25" description="down-slope position from the release centre of section 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 27, value reference 26 -->
    <ScalarVariable name="section_1_x_m" valueReference="26" description="down-slope position from the release centre of section 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-10000000.0" max="10000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 28, value reference 27 -->
    <ScalarVariable name="time" valueReference="27" description="time since release" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 29, value reference 28 -->
    <ScalarVariable name="x_c" valueReference="28" description="centre-of-mass position down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 30, value reference 29 -->
    <ScalarVariable name="u_c" valueReference="29" description="centre-of-mass speed down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 31, value reference 30 -->
    <ScalarVariable name="semi_length" valueReference="30" description="down-slope semi-axis g L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 32, value reference 31 -->
    <ScalarVariable name="semi_length_rate" valueReference="31" description="rate of the down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 33, value reference 32 -->
    <ScalarVariable name="semi_width" valueReference="32" description="cross-slope semi-axis f L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 34, value reference 33 -->
    <ScalarVariable name="semi_width_rate" valueReference="33" description="rate of the cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 35, value reference 34 -->
    <ScalarVariable name="front" valueReference="34" description="front position (x_c + g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 36, value reference 35 -->
    <ScalarVariable name="rear" valueReference="35" description="rear position (x_c - g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 37, value reference 36 -->
    <ScalarVariable name="front_speed" valueReference="36" description="front speed (u_c + g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 38, value reference 37 -->
    <ScalarVariable name="rear_speed" valueReference="37" description="rear speed (u_c - g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 39, value reference 38 -->
    <ScalarVariable name="peak_depth" valueReference="38" description="depth at the centre H/(g f)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40, value reference 39 -->
    <ScalarVariable name="footprint_area" valueReference="39" description="area of the elliptic footprint pi g f L_x L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 41, value reference 40 -->
    <ScalarVariable name="t" valueReference="40" description="dimensionless time t/sqrt(L_x/g)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 42, value reference 41 -->
    <ScalarVariable name="x_c_dimless" valueReference="41" description="dimensionless centre position" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 43, value reference 42 -->
    <ScalarVariable name="u_c_dimless" valueReference="42" description="dimensionless centre speed" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 44, value reference 43 -->
    <ScalarVariable name="g" valueReference="43" description="dimensionless down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 45, value reference 44 -->
    <ScalarVariable name="g_dot" valueReference="44" description="rate of g" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 46, value reference 45 -->
    <ScalarVariable name="f" valueReference="45" description="dimensionless cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 47, value reference 46 -->
    <ScalarVariable name="f_dot" valueReference="46" description="rate of f" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 48, value reference 47 -->
    <ScalarVariable name="mode" valueReference="47" description="down-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 49, value reference 48 -->
    <ScalarVariable name="mode_y" valueReference="48" description="cross-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 50, value reference 49 -->
    <ScalarVariable name="moving" valueReference="49" description="the pile moves" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 51, value reference 50 -->
    <ScalarVariable name="valid" valueReference="50" description="the similarity assumptions hold now (docs/model.md section 7)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 52, value reference 51 -->
    <ScalarVariable name="events" valueReference="51" description="number of events so far (starts, switches, deposits)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 53, value reference 52 -->
    <ScalarVariable name="probe_0_depth" valueReference="52" description="depth at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54, value reference 53 -->
    <ScalarVariable name="probe_0_u" valueReference="53" description="down-slope velocity at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 55, value reference 54 -->
    <ScalarVariable name="probe_0_v" valueReference="54" description="cross-slope velocity at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 56, value reference 55 -->
    <ScalarVariable name="probe_0_speed" valueReference="55" description="flow speed |u| at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 57, value reference 56 -->
    <ScalarVariable name="probe_0_pressure" valueReference="56" description="dynamic pressure rho |u|^2 at probe 0 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 58, value reference 57 -->
    <ScalarVariable name="probe_0_arrived" valueReference="57" description="the margin has reached probe 0 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 59, value reference 58 -->
    <ScalarVariable name="probe_0_arrival_time" valueReference="58" description="time the margin reached probe 0 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 60, value reference 59 -->
    <ScalarVariable name="probe_1_depth" valueReference="59" description="depth at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61, value reference 60 -->
    <ScalarVariable name="probe_1_u" valueReference="60" description="down-slope velocity at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 62, value reference 61 -->
    <ScalarVariable name="probe_1_v" valueReference="61" description="cross-slope velocity at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 63, value reference 62 -->
    <ScalarVariable name="probe_1_speed" valueReference="62" description="flow speed |u| at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 64, value reference 63 -->
    <ScalarVariable name="probe_1_pressure" valueReference="63" description="dynamic pressure rho |u|^2 at probe 1 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 65, value reference 64 -->
    <ScalarVariable name="probe_1_arrived" valueReference="64" description="the margin has reached probe 1 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 66, value reference 65 -->
    <ScalarVariable name="probe_1_arrival_time" valueReference="65" description="time the margin reached probe 1 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 67, value reference 66 -->
    <ScalarVariable name="probe_2_depth" valueReference="66" description="depth at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 68, value reference 67 -->
    <ScalarVariable name="probe_2_u" valueReference="67" description="down-slope velocity at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 69, value reference 68 -->
    <ScalarVariable name="probe_2_v" valueReference="68" description="cross-slope velocity at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 70, value reference 69 -->
    <ScalarVariable name="probe_2_speed" valueReference="69" description="flow speed |u| at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 71, value reference 70 -->
    <ScalarVariable name="probe_2_pressure" valueReference="70" description="dynamic pressure rho |u|^2 at probe 2 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 72, value reference 71 -->
    <ScalarVariable name="probe_2_arrived" valueReference="71" description="the margin has reached probe 2 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 73, value reference 72 -->
    <ScalarVariable name="probe_2_arrival_time" valueReference="72" description="time the margin reached probe 2 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 74, value reference 73 -->
    <ScalarVariable name="probe_3_depth" valueReference="73" description="depth at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75, value reference 74 -->
    <ScalarVariable name="probe_3_u" valueReference="74" description="down-slope velocity at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 76, value reference 75 -->
    <ScalarVariable name="probe_3_v" valueReference="75" description="cross-slope velocity at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 77, value reference 76 -->
    <ScalarVariable name="probe_3_speed" valueReference="76" description="flow speed |u| at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 78, value reference 77 -->
    <ScalarVariable name="probe_3_pressure" valueReference="77" description="dynamic pressure rho |u|^2 at probe 3 (0 outside the footprint and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 79, value reference 78 -->
    <ScalarVariable name="probe_3_arrived" valueReference="78" description="the margin has reached probe 3 (false while the slot is not in use)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 80, value reference 79 -->
    <ScalarVariable name="probe_3_arrival_time" valueReference="79" description="time the margin reached probe 3 (-1 until then and while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 81, value reference 80 -->
    <ScalarVariable name="section_0_flux" valueReference="80" description="volume flux through section 0 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 82, value reference 81 -->
    <ScalarVariable name="section_0_volume" valueReference="81" description="volume passed since the start through section 0 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 83, value reference 82 -->
    <ScalarVariable name="section_1_flux" valueReference="82" description="volume flux through section 1 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 84, value reference 83 -->
    <ScalarVariable name="section_1_volume" valueReference="83" description="volume passed since the start through section 1 (0 while the slot is not in use)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 85, value reference 84 -->
    <ScalarVariable name="der(x_c_dimless)" valueReference="84" description="rate of the dimensionless centre position" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="42"/>
    </ScalarVariable>
    <!-- index 86, value reference 85 -->
    <ScalarVariable name="der(u_c_dimless)" valueReference="85" description="rate of the dimensionless centre speed" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="43"/>
    </ScalarVariable>
    <!-- index 87, value reference 86 -->
    <ScalarVariable name="der(g)" valueReference="86" description="rate of g" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="44"/>
    </ScalarVariable>
    <!-- index 88, value reference 87 -->
    <ScalarVariable name="der(g_dot)" valueReference="87" description="rate of g_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="45"/>
    </ScalarVariable>
    <!-- index 89, value reference 88 -->
    <ScalarVariable name="der(f)" valueReference="88" description="rate of f" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="46"/>
    </ScalarVariable>
    <!-- index 90, value reference 89 -->
    <ScalarVariable name="der(f_dot)" valueReference="89" description="rate of f_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="47"/>
    </ScalarVariable>
    <!-- index 91, value reference 90 -->
    <ScalarVariable name="indicator_x" valueReference="90" description="down-slope switch: g_dot (extend), -g_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 92, value reference 91 -->
    <ScalarVariable name="indicator_y" valueReference="91" description="cross-slope switch: f_dot (extend), -f_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 93, value reference 92 -->
    <ScalarVariable name="indicator_motion" valueReference="92" description="moving: u_c - 1e-9 where static friction can hold the pile (the stop), else 1; at rest or deposited: -(A - C), the start" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 94, value reference 93 -->
    <ScalarVariable name="indicator_rear" valueReference="93" description="moving: the rear's speed u_c - g_dot (docs/model.md section 7); else 1" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 95, value reference 94 -->
    <ScalarVariable name="indicator_arrival_0" valueReference="94" description="arrival at probe 0: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 96, value reference 95 -->
    <ScalarVariable name="indicator_arrival_1" valueReference="95" description="arrival at probe 1: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 97, value reference 96 -->
    <ScalarVariable name="indicator_arrival_2" valueReference="96" description="arrival at probe 2: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 98, value reference 97 -->
    <ScalarVariable name="indicator_arrival_3" valueReference="97" description="arrival at probe 3: the coverage 1 - nu^2 - mu^2 there, rising through 0 when the margin reaches it; 1 once it has, and for a slot not in use" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="29" dependencies="42"/>
      <Unknown index="30" dependencies="43"/>
      <Unknown index="31" dependencies="44"/>
      <Unknown index="32" dependencies="45"/>
      <Unknown index="33" dependencies="46"/>
      <Unknown index="34" dependencies="47"/>
      <Unknown index="35" dependencies="42 44"/>
      <Unknown index="36" dependencies="42 44"/>
      <Unknown index="37" dependencies="43 45"/>
      <Unknown index="38" dependencies="43 45"/>
      <Unknown index="39" dependencies="44 46"/>
      <Unknown index="40" dependencies="44 46"/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies="42"/>
      <Unknown index="43" dependencies="43"/>
      <Unknown index="44" dependencies="44"/>
      <Unknown index="45" dependencies="45"/>
      <Unknown index="46" dependencies="46"/>
      <Unknown index="47" dependencies="47"/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies="42 44 46"/>
      <Unknown index="54" dependencies="42 43 44 45"/>
      <Unknown index="55" dependencies="46 47"/>
      <Unknown index="56" dependencies="42 43 44 45 46 47"/>
      <Unknown index="57" dependencies="42 43 44 45 46 47"/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies="42 44 46"/>
      <Unknown index="61" dependencies="42 43 44 45"/>
      <Unknown index="62" dependencies="46 47"/>
      <Unknown index="63" dependencies="42 43 44 45 46 47"/>
      <Unknown index="64" dependencies="42 43 44 45 46 47"/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies="42 44 46"/>
      <Unknown index="68" dependencies="42 43 44 45"/>
      <Unknown index="69" dependencies="46 47"/>
      <Unknown index="70" dependencies="42 43 44 45 46 47"/>
      <Unknown index="71" dependencies="42 43 44 45 46 47"/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies="42 44 46"/>
      <Unknown index="75" dependencies="42 43 44 45"/>
      <Unknown index="76" dependencies="46 47"/>
      <Unknown index="77" dependencies="42 43 44 45 46 47"/>
      <Unknown index="78" dependencies="42 43 44 45 46 47"/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies="42 43 44 45"/>
      <Unknown index="82" dependencies="42 44"/>
      <Unknown index="83" dependencies="42 43 44 45"/>
      <Unknown index="84" dependencies="42 44"/>
    </Outputs>
    <Derivatives>
      <Unknown index="85" dependencies="43"/>
      <Unknown index="86" dependencies="11 12 13 14 43 44 46"/>
      <Unknown index="87" dependencies="45"/>
      <Unknown index="88" dependencies="11 12 13 14 43 44 45 46"/>
      <Unknown index="89" dependencies="47"/>
      <Unknown index="90" dependencies="11 12 13 14 43 44 46 47"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="47" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="48" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="49" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="50" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="53" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="54" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="55" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="56" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="72" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="73" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="76" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="77" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
