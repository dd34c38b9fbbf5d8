<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->
<fmiModelDescription fmiVersion="3.0" modelName="avalanche_simsol" instantiationToken="{17b139f6-ca88-5047-fb99-f0924342ba91}" description="Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction" generationTool="avalanche-fmu 0.1.0" version="0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="avalanche_simsol" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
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
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m2" unit="m2"/>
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
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, with the reason (on unless switched off)"/>
    <Category name="logStatusWarning" description="calls that return fmi2Discard, with the reason"/>
    <Category name="logEvents" description="model events: start from rest, series hand-over, mode switches, deposit, with their times"/>
    <Category name="logValidity" description="validity warnings: the similarity assumptions (MODEL.md section 7) fail, the run goes on"/>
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
    <Float64 name="time" valueReference="14" description="time since release" causality="independent" variability="continuous" declaredType="s"/>
    <!-- index 16, value reference 15 -->
    <Float64 name="x_c" valueReference="15" description="centre-of-mass position down-slope" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 17, value reference 16 -->
    <Float64 name="u_c" valueReference="16" description="centre-of-mass speed down-slope" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 18, value reference 17 -->
    <Float64 name="semi_length" valueReference="17" description="down-slope semi-axis g L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 19, value reference 18 -->
    <Float64 name="semi_length_rate" valueReference="18" description="rate of the down-slope semi-axis" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 20, value reference 19 -->
    <Float64 name="semi_width" valueReference="19" description="cross-slope semi-axis f L_y" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 21, value reference 20 -->
    <Float64 name="semi_width_rate" valueReference="20" description="rate of the cross-slope semi-axis" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 22, value reference 21 -->
    <Float64 name="front" valueReference="21" description="front position (x_c + g) L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 23, value reference 22 -->
    <Float64 name="rear" valueReference="22" description="rear position (x_c - g) L_x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 24, value reference 23 -->
    <Float64 name="front_speed" valueReference="23" description="front speed (u_c + g')" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 25, value reference 24 -->
    <Float64 name="rear_speed" valueReference="24" description="rear speed (u_c - g')" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <!-- index 26, value reference 25 -->
    <Float64 name="peak_depth" valueReference="25" description="depth at the centre H/(g f)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <!-- index 27, value reference 26 -->
    <Float64 name="footprint_area" valueReference="26" description="area of the elliptic footprint pi g f L_x L_y" causality="output" variability="continuous" initial="calculated" declaredType="m2"/>
    <!-- index 28, value reference 27 -->
    <Float64 name="t" valueReference="27" description="dimensionless time t/sqrt(L_x/g)" causality="output" variability="continuous" initial="calculated"/>
    <!-- index 29, value reference 28 -->
    <Float64 name="x_c_dimless" valueReference="28" description="dimensionless centre position" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 30, value reference 29 -->
    <Float64 name="u_c_dimless" valueReference="29" description="dimensionless centre speed" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 31, value reference 30 -->
    <Float64 name="g" valueReference="30" description="dimensionless down-slope semi-axis" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 32, value reference 31 -->
    <Float64 name="g_dot" valueReference="31" description="rate of g" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 33, value reference 32 -->
    <Float64 name="f" valueReference="32" description="dimensionless cross-slope semi-axis" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 34, value reference 33 -->
    <Float64 name="f_dot" valueReference="33" description="rate of f" causality="output" variability="continuous" initial="calculated" reinit="true"/>
    <!-- index 35, value reference 34 -->
    <Enumeration name="mode" valueReference="34" description="down-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <!-- index 36, value reference 35 -->
    <Enumeration name="mode_y" valueReference="35" description="cross-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated" declaredType="Mode"/>
    <!-- index 37, value reference 36 -->
    <Boolean name="moving" valueReference="36" description="the pile moves" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 38, value reference 37 -->
    <Boolean name="valid" valueReference="37" description="the similarity assumptions hold now (MODEL.md section 7)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 39, value reference 38 -->
    <Int32 name="events" valueReference="38" description="number of events so far (starts, switches, deposits)" causality="output" variability="discrete" initial="calculated"/>
    <!-- index 40, value reference 39 -->
    <Float64 name="der(x_c_dimless)" valueReference="39" description="rate of the dimensionless centre position" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="28"/>
    <!-- index 41, value reference 40 -->
    <Float64 name="der(u_c_dimless)" valueReference="40" description="rate of the dimensionless centre speed" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="29"/>
    <!-- index 42, value reference 41 -->
    <Float64 name="der(g)" valueReference="41" description="rate of g" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="30"/>
    <!-- index 43, value reference 42 -->
    <Float64 name="der(g_dot)" valueReference="42" description="rate of g_dot" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="31"/>
    <!-- index 44, value reference 43 -->
    <Float64 name="der(f)" valueReference="43" description="rate of f" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="32"/>
    <!-- index 45, value reference 44 -->
    <Float64 name="der(f_dot)" valueReference="44" description="rate of f_dot" causality="local" variability="continuous" initial="calculated" declaredType="1/s" derivative="33"/>
    <!-- index 46, value reference 45 -->
    <Float64 name="indicator_x" valueReference="45" description="down-slope switch: g_dot (extend), -g_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 47, value reference 46 -->
    <Float64 name="indicator_y" valueReference="46" description="cross-slope switch: f_dot (extend), -f_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 48, value reference 47 -->
    <Float64 name="indicator_motion" valueReference="47" description="moving: u_c - 1e-9 where static friction can hold the pile (the stop), else 1; at rest or deposited: -(A - C), the start" causality="local" variability="continuous" initial="calculated"/>
    <!-- index 49, value reference 48 -->
    <Float64 name="indicator_rear" valueReference="48" description="moving: the rear's speed u_c - g_dot (MODEL.md section 7); else 1" causality="local" variability="continuous" initial="calculated"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="15" dependencies="28"/>
    <Output valueReference="16" dependencies="29"/>
    <Output valueReference="17" dependencies="30"/>
    <Output valueReference="18" dependencies="31"/>
    <Output valueReference="19" dependencies="32"/>
    <Output valueReference="20" dependencies="33"/>
    <Output valueReference="21" dependencies="28 30"/>
    <Output valueReference="22" dependencies="28 30"/>
    <Output valueReference="23" dependencies="29 31"/>
    <Output valueReference="24" dependencies="29 31"/>
    <Output valueReference="25" dependencies="30 32"/>
    <Output valueReference="26" dependencies="30 32"/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <ContinuousStateDerivative valueReference="39" dependencies="29"/>
    <ContinuousStateDerivative valueReference="40" dependencies="10 11 12 13 29 30 32"/>
    <ContinuousStateDerivative valueReference="41" dependencies="31"/>
    <ContinuousStateDerivative valueReference="42" dependencies="10 11 12 13 29 30 31 32"/>
    <ContinuousStateDerivative valueReference="43" dependencies="33"/>
    <ContinuousStateDerivative valueReference="44" dependencies="10 11 12 13 29 30 32 33"/>
    <InitialUnknown valueReference="15" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="16" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="17" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="18" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="19" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="20" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="21" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="22" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="23" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="24" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="25" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="26" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="27" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="28" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="29" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="30" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="31" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="32" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="33" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="34" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="35" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="37" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="38" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    <EventIndicator valueReference="45"/>
    <EventIndicator valueReference="46"/>
    <EventIndicator valueReference="47"/>
    <EventIndicator valueReference="48"/>
  </ModelStructure>
</fmiModelDescription>
