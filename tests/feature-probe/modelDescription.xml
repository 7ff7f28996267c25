<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="feature_probe" guid="{6f1c2a4e-9d3b-4c8a-b1e5-7a2f0c9d4e61}" description="Test FMU: an enumeration, String variables, a declared type with a unit, states with settable start values, discrete inputs and a termination request" author="fescycle project" version="0.1.0" generationTool="fmi2-export (fescycle)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="feature_probe" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Mode">
      <Enumeration>
        <Item name="decay" value="1" description="dx/dt = -rate x"/>
        <Item name="grow" value="2" description="dx/dt = rate x"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real unit="m/s2"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="mode" valueReference="0" causality="parameter" variability="fixed" description="Sign of x's rate: decay (dx/dt = -rate x) or grow (dx/dt = rate x)">
      <Enumeration declaredType="Mode" start="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="rate" valueReference="1" causality="parameter" variability="fixed" description="Rate of x">
      <Real start="0.5" unit="1/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="gravity" valueReference="2" causality="parameter" variability="fixed" description="Acceleration of velocity (declared type Acceleration, whose unit is m/s2)">
      <Real declaredType="Acceleration" start="-9.81" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="gain" valueReference="3" causality="parameter" variability="fixed" description="Gain of y = gain u + x">
      <Real start="2" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="offset" valueReference="4" causality="parameter" variability="fixed" description="Offset of level_out = level + offset">
      <Integer start="0" min="-1000" max="1000"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="label" valueReference="5" causality="parameter" variability="fixed" description="Prefix of echo = label &quot;:&quot; command">
      <String start="probe"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="stop_at" valueReference="6" causality="parameter" variability="fixed" description="The first step that reaches this time asks the master to end the simulation">
      <Real start="1000000000" unit="s" min="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="u" valueReference="100" causality="input" variability="continuous" description="Input of y">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="level" valueReference="101" causality="input" variability="discrete" description="Input of level_out">
      <Integer start="0" min="-1000000" max="1000000"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="enabled" valueReference="102" causality="input" variability="discrete" description="Input of enabled_out">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="command" valueReference="103" causality="input" variability="discrete" description="Input of echo">
      <String start="idle"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="x" valueReference="200" causality="output" variability="continuous" initial="exact" description="A state with a settable start value: dx/dt = -rate x (decay) or rate x (grow)">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="velocity" valueReference="201" causality="output" variability="continuous" initial="exact" description="A second state: dv/dt = gravity">
      <Real start="0" unit="m/s"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="y" valueReference="202" causality="output" variability="continuous" description="y = gain u + x">
      <Real/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="level_out" valueReference="203" causality="output" variability="discrete" description="level_out = level + offset">
      <Integer/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="enabled_out" valueReference="204" causality="output" variability="discrete" description="enabled_out = enabled">
      <Boolean/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="echo" valueReference="205" causality="output" variability="discrete" description="echo = label &quot;:&quot; command">
      <String/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="mode_out" valueReference="206" causality="output" variability="discrete" description="The mode, as an Enumeration output">
      <Enumeration declaredType="Mode"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="steps" valueReference="207" causality="output" variability="discrete" description="Steps taken since initialisation">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 12 13"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 9 12 13"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 10 12 13"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 11 12 13"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 12 13"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 12 13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
