<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->
<fmiModelDescription fmiVersion="2.0" modelName="avalanche_simsol" guid="{4df5b137-7567-9f24-bb11-d5ec7eee6dda}" description="Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction" generationTool="avalanche-fmu 0.1.0" version="0.1.0" variableNamingConvention="flat" numberOfEventIndicators="4">
  <ModelExchange modelIdentifier="avalanche_simsol" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logValidity" description="validity warnings: the similarity assumptions (MODEL.md section 7) fail, the run goes on"/>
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
    <ScalarVariable name="time" valueReference="14" description="time since release" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 16, value reference 15 -->
    <ScalarVariable name="x_c" valueReference="15" description="centre-of-mass position down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 17, value reference 16 -->
    <ScalarVariable name="u_c" valueReference="16" description="centre-of-mass speed down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 18, value reference 17 -->
    <ScalarVariable name="semi_length" valueReference="17" description="down-slope semi-axis g L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19, value reference 18 -->
    <ScalarVariable name="semi_length_rate" valueReference="18" description="rate of the down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20, value reference 19 -->
    <ScalarVariable name="semi_width" valueReference="19" description="cross-slope semi-axis f L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 21, value reference 20 -->
    <ScalarVariable name="semi_width_rate" valueReference="20" description="rate of the cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22, value reference 21 -->
    <ScalarVariable name="front" valueReference="21" description="front position (x_c + g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23, value reference 22 -->
    <ScalarVariable name="rear" valueReference="22" description="rear position (x_c - g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 24, value reference 23 -->
    <ScalarVariable name="front_speed" valueReference="23" description="front speed (u_c + g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 25, value reference 24 -->
    <ScalarVariable name="rear_speed" valueReference="24" description="rear speed (u_c - g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 26, value reference 25 -->
    <ScalarVariable name="peak_depth" valueReference="25" description="depth at the centre H/(g f)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 27, value reference 26 -->
    <ScalarVariable name="footprint_area" valueReference="26" description="area of the elliptic footprint pi g f L_x L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 28, value reference 27 -->
    <ScalarVariable name="t" valueReference="27" description="dimensionless time t/sqrt(L_x/g)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 29, value reference 28 -->
    <ScalarVariable name="x_c_dimless" valueReference="28" description="dimensionless centre position" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 30, value reference 29 -->
    <ScalarVariable name="u_c_dimless" valueReference="29" description="dimensionless centre speed" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 31, value reference 30 -->
    <ScalarVariable name="g" valueReference="30" description="dimensionless down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 32, value reference 31 -->
    <ScalarVariable name="g_dot" valueReference="31" description="rate of g" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 33, value reference 32 -->
    <ScalarVariable name="f" valueReference="32" description="dimensionless cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 34, value reference 33 -->
    <ScalarVariable name="f_dot" valueReference="33" description="rate of f" causality="output" variability="continuous" initial="calculated">
      <Real reinit="true"/>
    </ScalarVariable>
    <!-- index 35, value reference 34 -->
    <ScalarVariable name="mode" valueReference="34" description="down-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 36, value reference 35 -->
    <ScalarVariable name="mode_y" valueReference="35" description="cross-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 37, value reference 36 -->
    <ScalarVariable name="moving" valueReference="36" description="the pile moves" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 38, value reference 37 -->
    <ScalarVariable name="valid" valueReference="37" description="the similarity assumptions hold now (MODEL.md section 7)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 39, value reference 38 -->
    <ScalarVariable name="events" valueReference="38" description="number of events so far (starts, switches, deposits)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 40, value reference 39 -->
    <ScalarVariable name="der(x_c_dimless)" valueReference="39" description="rate of the dimensionless centre position" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="29"/>
    </ScalarVariable>
    <!-- index 41, value reference 40 -->
    <ScalarVariable name="der(u_c_dimless)" valueReference="40" description="rate of the dimensionless centre speed" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="30"/>
    </ScalarVariable>
    <!-- index 42, value reference 41 -->
    <ScalarVariable name="der(g)" valueReference="41" description="rate of g" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="31"/>
    </ScalarVariable>
    <!-- index 43, value reference 42 -->
    <ScalarVariable name="der(g_dot)" valueReference="42" description="rate of g_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="32"/>
    </ScalarVariable>
    <!-- index 44, value reference 43 -->
    <ScalarVariable name="der(f)" valueReference="43" description="rate of f" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="33"/>
    </ScalarVariable>
    <!-- index 45, value reference 44 -->
    <ScalarVariable name="der(f_dot)" valueReference="44" description="rate of f_dot" causality="local" variability="continuous" initial="calculated">
      <Real unit="1/s" derivative="34"/>
    </ScalarVariable>
    <!-- index 46, value reference 45 -->
    <ScalarVariable name="indicator_x" valueReference="45" description="down-slope switch: g_dot (extend), -g_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 47, value reference 46 -->
    <ScalarVariable name="indicator_y" valueReference="46" description="cross-slope switch: f_dot (extend), -f_dot (contract), min(-a, p) (stick); 1 when not watched" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 48, value reference 47 -->
    <ScalarVariable name="indicator_motion" valueReference="47" description="moving: u_c - 1e-9 where static friction can hold the pile (the stop), else 1; at rest or deposited: -(A - C), the start" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 49, value reference 48 -->
    <ScalarVariable name="indicator_rear" valueReference="48" description="moving: the rear's speed u_c - g_dot (MODEL.md section 7); else 1" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies="29"/>
      <Unknown index="17" dependencies="30"/>
      <Unknown index="18" dependencies="31"/>
      <Unknown index="19" dependencies="32"/>
      <Unknown index="20" dependencies="33"/>
      <Unknown index="21" dependencies="34"/>
      <Unknown index="22" dependencies="29 31"/>
      <Unknown index="23" dependencies="29 31"/>
      <Unknown index="24" dependencies="30 32"/>
      <Unknown index="25" dependencies="30 32"/>
      <Unknown index="26" dependencies="31 33"/>
      <Unknown index="27" dependencies="31 33"/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="40" dependencies="30"/>
      <Unknown index="41" dependencies="11 12 13 14 30 31 33"/>
      <Unknown index="42" dependencies="32"/>
      <Unknown index="43" dependencies="11 12 13 14 30 31 32 33"/>
      <Unknown index="44" dependencies="34"/>
      <Unknown index="45" dependencies="11 12 13 14 30 31 33 34"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
