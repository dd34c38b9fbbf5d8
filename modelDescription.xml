<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table of fmu/src/variables.rs by the binary gen-model-description of the crate avalanche-fmu (a test fails when this file differs from it). Do not edit. -->
<fmiModelDescription fmiVersion="2.0" modelName="avalanche_simsol" guid="{2e0b1dd9-a4c6-c4f0-210b-7e762b9c2adf}" description="Similarity solution of a finite granular avalanche on an inclined plane with Coulomb and Voellmy bed friction" generationTool="avalanche-fmu 0.1.0" version="0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="avalanche_simsol" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="rest" value="1" description="released, not moving (slope too gentle to start)"/>
        <Item name="extend" value="2" description="moving, extending (active pressure)"/>
        <Item name="contract" value="3" description="moving, contracting (passive pressure)"/>
        <Item name="stick" value="4" description="moving, rigid along this axis"/>
        <Item name="deposited" value="5" description="stopped after moving, held by static friction"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Method">
      <Enumeration>
        <Item name="rk4" value="1" description="classical Runge-Kutta 4, fixed step"/>
        <Item name="dopri5" value="2" description="Dormand-Prince 5(4), adaptive (default)"/>
        <Item name="dop853" value="3" description="Dormand-Prince 8(5,3), adaptive, for tight tolerances"/>
        <Item name="rodas4" value="4" description="RODAS4 Rosenbrock, L-stable, adaptive"/>
        <Item name="auto" value="5" description="DOPRI5 with stiffness detection, switching to RODAS4"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="calls that return fmi2Error or fmi2Fatal, with the reason (on unless switched off)"/>
    <Category name="logStatusWarning" description="calls that return fmi2Discard, with the reason"/>
    <Category name="logEvents" description="model events: start from rest, series hand-over, mode switches, deposit, with their times"/>
    <Category name="logValidity" description="validity warnings: the similarity assumptions (MODEL.md section 7) fail, the run goes on"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.5" tolerance="1e-8"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="release_semi_length" valueReference="0" description="L_x: down-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="release_semi_width" valueReference="1" description="L_y: cross-slope semi-axis of the pile at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="release_height" valueReference="2" description="H: height of the pile at its centre at release" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="gravity" valueReference="3" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="internal_friction" valueReference="4" description="internal friction angle phi (mean bed friction must not exceed it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="initial_speed" valueReference="5" description="initial down-slope speed of the centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="method" valueReference="6" description="integration method" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Method" start="2"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="rtol" valueReference="7" description="relative tolerance of the adaptive integrators (a tolerance given to fmi2SetupExperiment replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-15" max="1.0" start="1e-8"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="atol" valueReference="8" description="absolute tolerance of the adaptive integrators (dimensionless state), &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="1e-10"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="slope" valueReference="9" description="slope angle zeta of the plane (lower it to let the pile run out and deposit)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="0.6981317007977318"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="bed_friction_front" valueReference="10" description="bed friction angle at the front of the pile" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="0.6108652381980153"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="bed_friction_rear" valueReference="11" description="bed friction angle at the rear of the pile" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="0.0" max="1.5707963267948966" start="0.4363323129985824"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="voellmy_xi" valueReference="12" description="Voellmy drag coefficient xi (inf: no drag)" causality="input" variability="continuous">
      <Real unit="m/s2" min="0.0" start="1000.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="time" valueReference="13" description="time since release" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="x_c" valueReference="14" description="centre-of-mass position down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="u_c" valueReference="15" description="centre-of-mass speed down-slope" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="semi_length" valueReference="16" description="down-slope semi-axis g L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="semi_length_rate" valueReference="17" description="rate of the down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="semi_width" valueReference="18" description="cross-slope semi-axis f L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="semi_width_rate" valueReference="19" description="rate of the cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="front" valueReference="20" description="front position (x_c + g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="rear" valueReference="21" description="rear position (x_c - g) L_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="front_speed" valueReference="22" description="front speed (u_c + g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="rear_speed" valueReference="23" description="rear speed (u_c - g')" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="peak_depth" valueReference="24" description="depth at the centre H/(g f)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="footprint_area" valueReference="25" description="area of the elliptic footprint pi g f L_x L_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="t" valueReference="26" description="dimensionless time t/sqrt(L_x/g)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="x_c_dimless" valueReference="27" description="dimensionless centre position" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="u_c_dimless" valueReference="28" description="dimensionless centre speed" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="g" valueReference="29" description="dimensionless down-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="g_dot" valueReference="30" description="rate of g" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="f" valueReference="31" description="dimensionless cross-slope semi-axis" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="f_dot" valueReference="32" description="rate of f" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="mode" valueReference="33" description="down-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="mode_y" valueReference="34" description="cross-slope mode: rest, extend, contract, stick, deposited" causality="output" variability="discrete" initial="calculated">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="moving" valueReference="35" description="the pile moves" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="valid" valueReference="36" description="the similarity assumptions hold now (MODEL.md section 7)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="events" valueReference="37" description="number of events so far (starts, switches, deposits)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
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
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
