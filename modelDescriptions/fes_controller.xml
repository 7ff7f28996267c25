<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="fes_controller" guid="{6f1c2a1e-5b7d-4c1a-9b1e-0fe5b1cec0de}" description="FES-cycling stimulation control (PID / fuzzy) and flywheel clutch logic" author="fescycle project" version="0.1.0" generationTool="fmi2-export (fescycle)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="fes_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="rpm" factor="9.54929658551372"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="us"><BaseUnit s="1" factor="1e-6"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.005"/>
  <VendorAnnotations>
    <Tool name="fescycle">
      <Modes>
        <Variable name="reference_mode">
          <Item name="knee_trajectory" value="1" description="knee trajectory, chapter 3: inputs right/left_knee_reference"/>
          <Item name="cadence" value="2" description="cadence, chapters 4-6"/>
        </Variable>
        <Variable name="law">
          <Item name="pid" value="1" description="PID, eq. 3.1, derivative filter, anti-windup"/>
          <Item name="mamdani" value="2" description="Mamdani PD-like fuzzy, Tables 3.1/4.4"/>
          <Item name="pattern" value="3" description="learned pattern of crank angle and error, pattern_base_k + pattern_gain_k * e, not in the thesis"/>
        </Variable>
        <Variable name="clutch_logic">
          <Item name="off" value="0" description="no logic, the clutch stays released"/>
          <Item name="boolean_crank" value="1" description="Boolean logic on crank and flywheel speed, ch. 3 scenario II, ch. 5"/>
          <Item name="fuzzy_crank" value="2" description="Sugeno logic on crank and flywheel speed, Table 4.5 (ch. 4, 5.6, 6)"/>
          <Item name="fuzzy_knee" value="3" description="Sugeno logic on knee speed, flywheel speed, tracking-error sign and crank side, Table 3.2 (ch. 3 scenario I)"/>
          <Item name="always" value="4" description="engaged from clutch_activation_time on: a fixed flywheel, thesis 5.2 (the baseline)"/>
        </Variable>
        <Variable name="clutch_rule_table">
          <Item name="printed" value="0" description="Off on the diagonal, as printed"/>
          <Item name="principle" value="1" description="decided by the sign of the speed difference (the thesis's principle: assist when the crank is slow and the flywheel faster, brake when fast and the flywheel slower)"/>
        </Variable>
      </Modes>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="sample_period" valueReference="0" causality="parameter" variability="fixed" description="Controller sample period; a communication step runs every tick in it (thesis: 200 Hz)">
      <Real start="0.005" unit="s" min="0.0001" max="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="reference_mode" valueReference="1" causality="parameter" variability="fixed" description="What the laws track: 1 knee_trajectory (knee trajectory, chapter 3: inputs right/left_knee_reference), 2 cadence (cadence, chapters 4-6)">
      <Integer start="2" min="1" max="2"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="law" valueReference="2" causality="parameter" variability="fixed" description="Control law: 1 pid (PID, eq. 3.1, derivative filter, anti-windup), 2 mamdani (Mamdani PD-like fuzzy, Tables 3.1/4.4), 3 pattern (learned pattern of crank angle and error, pattern_base_k + pattern_gain_k * e, not in the thesis)">
      <Integer start="2" min="1" max="3"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="cadence_reference" valueReference="3" causality="parameter" variability="tunable" description="Cadence reference (35 rpm); also the reference of the crank clutch logics">
      <Real start="3.665191429188092" unit="rad/s" displayUnit="rpm" min="0" max="100"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="pulse_width_max" valueReference="4" causality="parameter" variability="fixed" description="Pulse widths are saturated to [0, pulse_width_max]">
      <Real start="500" unit="us" min="1" max="1000"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="push_start" valueReference="5" causality="parameter" variability="fixed" description="K8: start of the push window on each leg's own crank angle, in [0, 360) deg (Table 6.1)">
      <Real start="0.171438456435647" unit="rad" displayUnit="deg" min="0" max="6.283185307179586"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="push_end" valueReference="6" causality="parameter" variability="fixed" description="K9: end of the push window (half-open; start &gt; end wraps through 360 deg) (Table 6.1)">
      <Real start="2.13310650520243" unit="rad" displayUnit="deg" min="0" max="6.283185307179586"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="resist_enabled" valueReference="7" causality="parameter" variability="fixed" description="Stimulate in the resist window to brake (chapters 3.3-3.4, 4.5.1)">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="resist_start" valueReference="8" causality="parameter" variability="fixed" description="Start of the resist window on the leg's own crank angle (not printed in the thesis; chosen)">
      <Real start="5.235987755982989" unit="rad" displayUnit="deg" min="0" max="6.283185307179586"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="resist_end" valueReference="9" causality="parameter" variability="fixed" description="End of the resist window (half-open, may wrap)">
      <Real start="6.1086523819801535" unit="rad" displayUnit="deg" min="0" max="6.283185307179586"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="k1_error_gain" valueReference="10" causality="parameter" variability="fixed" description="K1 push fuzzy error gain, per degree of knee error (mode 1) or per deg/s of cadence error (mode 2), so the thesis's values apply (Table 6.1 0.0139; ch. 3 G1 0.008)">
      <Real start="0.0139" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="k2_change_gain" valueReference="11" causality="parameter" variability="fixed" description="K2 push fuzzy change-of-error gain, per deg/s (mode 1) or per deg/s2 (mode 2), rate per second (Table 6.1 0.0166; ch. 3 G2 0.0032)">
      <Real start="0.0166" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="k3_output_gain" valueReference="12" causality="parameter" variability="fixed" description="K3 push fuzzy output gain (Table 6.1 246.269; ch. 3 G3 900)">
      <Real start="246.269" unit="us" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="k4_reference_pulse_width" valueReference="13" causality="parameter" variability="fixed" description="K4 reference pulse width added to the push fuzzy output (Table 6.1 212.03; ch. 3: 0)">
      <Real start="212.0339" unit="us" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="k6_output_min" valueReference="14" causality="parameter" variability="fixed" description="K6 lower saturation of the push FLC output before K3, in [-1, 1], &lt;= K7 (Table 6.1 -0.6684)">
      <Real start="-0.6684" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="k7_output_max" valueReference="15" causality="parameter" variability="fixed" description="K7 upper saturation of the push FLC output before K3, in [-1, 1] (Table 6.1 0.6917)">
      <Real start="0.6917" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="resist_k1_error_gain" valueReference="16" causality="parameter" variability="fixed" description="Resist fuzzy error gain, per degree (mode 1) or per deg/s (mode 2) of the braking error (ch. 3 G4 0.016)">
      <Real start="0.0139" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="resist_k2_change_gain" valueReference="17" causality="parameter" variability="fixed" description="Resist fuzzy change-of-error gain, per deg/s (mode 1) or per deg/s2 (mode 2) (ch. 3 G5 0.0034)">
      <Real start="0.0166" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="resist_k3_output_gain" valueReference="18" causality="parameter" variability="fixed" description="Resist fuzzy output gain (ch. 3 G6 900)">
      <Real start="246.269" unit="us" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="resist_k4_reference_pulse_width" valueReference="19" causality="parameter" variability="fixed" description="Resist reference pulse width">
      <Real start="0" unit="us" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="resist_k6_output_min" valueReference="20" causality="parameter" variability="fixed" description="Resist FLC output lower saturation, in [-1, 1], &lt;= resist_k7_output_max">
      <Real start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="resist_k7_output_max" valueReference="21" causality="parameter" variability="fixed" description="Resist FLC output upper saturation, in [-1, 1]">
      <Real start="1" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="push_kp" valueReference="22" causality="parameter" variability="fixed" description="Push PID proportional gain, us per degree of knee error (mode 1) or per deg/s of cadence error (mode 2) (PID1/PID4: 3.6)">
      <Real start="3.6" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="push_ki" valueReference="23" causality="parameter" variability="fixed" description="Push PID integral gain, us per degree-second (mode 1) or per degree (mode 2) (thesis: 0)">
      <Real start="0" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="push_kd" valueReference="24" causality="parameter" variability="fixed" description="Push PID derivative gain, us per deg/s (mode 1) or per deg/s2 (mode 2) (PID1/PID4: 2.1)">
      <Real start="2.1" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="resist_kp" valueReference="25" causality="parameter" variability="fixed" description="Resist PID proportional gain, us per degree (mode 1) or per deg/s (mode 2) (PID2/PID3: 4)">
      <Real start="4" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="resist_ki" valueReference="26" causality="parameter" variability="fixed" description="Resist PID integral gain, us per degree-second (mode 1) or per degree (mode 2) (thesis: 0)">
      <Real start="0" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="resist_kd" valueReference="27" causality="parameter" variability="fixed" description="Resist PID derivative gain, us per deg/s (mode 1) or per deg/s2 (mode 2) (PID2/PID3: 1.8)">
      <Real start="1.8" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="derivative_filter_time" valueReference="28" causality="parameter" variability="fixed" description="First-order filter time constant of the error rate (PID derivative and fuzzy change of error); 0 = backward difference">
      <Real start="0.01" unit="s" min="0" max="10"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="clutch_logic" valueReference="29" causality="parameter" variability="fixed" description="Flywheel clutch logic: 0 off (no logic, the clutch stays released), 1 boolean_crank (Boolean logic on crank and flywheel speed, ch. 3 scenario II, ch. 5), 2 fuzzy_crank (Sugeno logic on crank and flywheel speed, Table 4.5 (ch. 4, 5.6, 6)), 3 fuzzy_knee (Sugeno logic on knee speed, flywheel speed, tracking-error sign and crank side, Table 3.2 (ch. 3 scenario I)), 4 always (engaged from clutch_activation_time on: a fixed flywheel, thesis 5.2 (the baseline))">
      <Integer start="2" min="0" max="4"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="favsf" valueReference="30" causality="parameter" variability="fixed" description="K5 flywheel angular velocity scaling factor applied before comparison (Table 6.1 0.3201; ch. 5 uses the gear ratio)">
      <Real start="0.3201" min="0.01" max="100"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="clutch_activation_time" valueReference="31" causality="parameter" variability="fixed" description="K11: the clutch logic acts only from this time after the start (Table 6.1 1.6429)">
      <Real start="1.6429" unit="s" min="0" max="100000"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="clutch_threshold" valueReference="32" causality="parameter" variability="fixed" description="The clutch engages while clutch_decision &gt; threshold, in [0, 1) (not printed in the thesis)">
      <Real start="0.5" min="0" max="0.999"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="clutch_min_dwell" valueReference="33" causality="parameter" variability="fixed" description="Hold each clutch decision at least this long (rounded up to whole ticks); 0 = the thesis">
      <Real start="0" unit="s" min="0" max="10"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="clutch_hysteresis" valueReference="34" causality="parameter" variability="fixed" description="While engaged, the crank logics see the crank speed moved h away from the reference and the flywheel h the other way; 0 = the thesis">
      <Real start="0" unit="rad/s" min="0" max="100"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="clutch_mf_spacing" valueReference="35" causality="parameter" variability="fixed" description="fuzzy_crank: spacing of the modified-Gaussian sets VerySlow..VeryFast, centred at reference + (-1.5, -0.5, 0.5, 1.5) spacing, 50 % overlap">
      <Real start="0.5235987755982988" unit="rad/s" displayUnit="rpm" min="0.001" max="100"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="knee_logic_speed_max" valueReference="36" causality="parameter" variability="fixed" description="fuzzy_knee: Gaussian sets Low..V.Fast equally spaced on [0, this] for |knee speed| and scaled flywheel speed">
      <Real start="6" unit="rad/s" min="0.001" max="100"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="knee_logic_error_width" valueReference="37" causality="parameter" variability="fixed" description="fuzzy_knee: PI-shaped Neg/Pos tracking-error sets cross at 0 and are full beyond -/+ this">
      <Real start="0.03490658503988659" unit="rad" displayUnit="deg" min="0.0001" max="3.141592653589793"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="knee_logic_right_centre" valueReference="38" causality="parameter" variability="fixed" description="fuzzy_knee: centre of the PI-shaped Right crank-angle set (Left is 180 deg later)">
      <Real start="1.5707963267948966" unit="rad" displayUnit="deg" min="0" max="6.283185307179586"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="cadence_reference_from_input" valueReference="39" causality="parameter" variability="fixed" description="Take the cadence reference from the input cadence_reference_signal instead of the parameter">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="clutch_rule_table" valueReference="40" causality="parameter" variability="fixed" description="Diagonal of Tables 4.5 / 3.2 (crank and flywheel, or knee and flywheel, in the same set): 0 printed (Off on the diagonal, as printed), 1 principle (decided by the sign of the speed difference (the thesis's principle: assist when the crank is slow and the flywheel faster, brake when fast and the flywheel slower))">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="pattern_base_1" valueReference="41" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 1">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="pattern_base_2" valueReference="42" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 2">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="pattern_base_3" valueReference="43" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 3">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="pattern_base_4" valueReference="44" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 4">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="pattern_base_5" valueReference="45" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 5">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="pattern_base_6" valueReference="46" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 6">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="pattern_base_7" valueReference="47" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 7">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="pattern_base_8" valueReference="48" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 8">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="pattern_base_9" valueReference="49" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 9">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="pattern_base_10" valueReference="50" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 10">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="pattern_base_11" valueReference="51" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 11">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="pattern_base_12" valueReference="52" causality="parameter" variability="fixed" description="law 3: pattern base pulse width at node k, (k - 1) * 30 deg of the leg's own crank angle (periodic piecewise-linear between the 12 nodes), k = 12">
      <Real start="0" unit="us" min="-2000" max="2000"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="pattern_gain_1" valueReference="53" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 1">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="pattern_gain_2" valueReference="54" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 2">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="pattern_gain_3" valueReference="55" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 3">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="pattern_gain_4" valueReference="56" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 4">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="pattern_gain_5" valueReference="57" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 5">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="pattern_gain_6" valueReference="58" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 6">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="pattern_gain_7" valueReference="59" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 7">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="pattern_gain_8" valueReference="60" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 8">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="pattern_gain_9" valueReference="61" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 9">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="pattern_gain_10" valueReference="62" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 10">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="pattern_gain_11" valueReference="63" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 11">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="pattern_gain_12" valueReference="64" causality="parameter" variability="fixed" description="law 3: pattern gain at node k, (k - 1) * 30 deg, us per deg/s of cadence error (mode 2) or per degree of knee error (mode 1), k = 12">
      <Real start="0" min="-100" max="100"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="crank_angle" valueReference="200" causality="input" variability="continuous" description="Crank angle (any value; wrapped internally). Right leg's own angle; left = +180 deg">
      <Real start="1.9198621771937625" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="crank_speed" valueReference="201" causality="input" variability="continuous" description="Crank speed">
      <Real start="0" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="flywheel_speed" valueReference="202" causality="input" variability="continuous" description="Flywheel speed (its own, not referred); multiplied by favsf before comparison">
      <Real start="0" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="right_knee_angle" valueReference="203" causality="input" variability="continuous" description="Right knee flexion angle">
      <Real start="0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="left_knee_angle" valueReference="204" causality="input" variability="continuous" description="Left knee flexion angle">
      <Real start="0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="right_knee_speed" valueReference="205" causality="input" variability="continuous" description="Right knee flexion speed">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="left_knee_speed" valueReference="206" causality="input" variability="continuous" description="Left knee flexion speed">
      <Real start="0" unit="rad/s"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="right_knee_reference" valueReference="207" causality="input" variability="continuous" description="Right knee reference angle (reference_mode 1)">
      <Real start="0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="left_knee_reference" valueReference="208" causality="input" variability="continuous" description="Left knee reference angle (reference_mode 1)">
      <Real start="0" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="cadence_reference_signal" valueReference="209" causality="input" variability="continuous" description="Cadence reference used when cadence_reference_from_input">
      <Real start="3.665191429188092" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="right_pulse_width" valueReference="300" causality="output" variability="continuous" description="Right quadriceps pulse width, saturated to [0, pulse_width_max]">
      <Real unit="us"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="left_pulse_width" valueReference="301" causality="output" variability="continuous" description="Left quadriceps pulse width, saturated to [0, pulse_width_max]">
      <Real unit="us"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="clutch_command" valueReference="302" causality="output" variability="discrete" description="Clutch engage command (after threshold, activation time, hysteresis, dwell)">
      <Boolean/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="right_phase" valueReference="303" causality="output" variability="discrete" description="Right leg phase: 0 rest, 1 push, 2 resist">
      <Integer/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="left_phase" valueReference="304" causality="output" variability="discrete" description="Left leg phase: 0 rest, 1 push, 2 resist">
      <Integer/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="clutch_decision" valueReference="305" causality="output" variability="continuous" description="Clutch logic decision value before the threshold (0..1; Boolean logic 0 or 1)">
      <Real/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="cadence_error" valueReference="306" causality="output" variability="continuous" description="Cadence reference - crank speed (positive = too slow)">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="right_tracking_error" valueReference="307" causality="output" variability="continuous" description="Right knee angle - reference (positive = more flexed than the reference)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="left_tracking_error" valueReference="308" causality="output" variability="continuous" description="Left knee angle - reference (positive = more flexed than the reference)">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="flywheel_speed_scaled" valueReference="309" causality="output" variability="continuous" description="favsf * flywheel_speed, as the clutch logic compares it">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="clutch_active" valueReference="310" causality="output" variability="discrete" description="The clutch logic is past clutch_activation_time">
      <Boolean/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="controller_ticks" valueReference="311" causality="output" variability="discrete" description="Controller ticks run since the start (tick 0 at the start time)">
      <Integer/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="right_unsaturated_pulse_width" valueReference="312" causality="output" variability="continuous" description="Right law output before saturation (0 at rest)">
      <Real unit="us"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="left_unsaturated_pulse_width" valueReference="313" causality="output" variability="continuous" description="Left law output before saturation (0 at rest)">
      <Real unit="us"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 67 75"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 73"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 70 74"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 68"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
