<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="dahlquist" guid="{3c9e5b1a-7d42-4f0e-9a6b-2e8d1c5f0b73}" description="Dahlquist's test equation dx/dt = -k x (an example FMU of fmi2-export and fmi3-export)" author="fescycle project" version="0.1.0" generationTool="fmi2-export (fescycle)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="dahlquist" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed" description="Decay rate k of dx/dt = -k x">
      <Real start="1" unit="1/s" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="u" valueReference="2" causality="input" variability="continuous" description="Forcing u of dx/dt = -k x + u, held over each step">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="exact" description="The state x, x(0) its start value (settable before initialisation)">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
