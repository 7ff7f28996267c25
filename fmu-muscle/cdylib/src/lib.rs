fmi2_export::export_fmu!(fmu_muscle::fmu::MuscleFmu);
fmi3_export::export_fmu3!(fmu_muscle::fmu::MuscleFmu);
