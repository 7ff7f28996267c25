fmi2_export::export_fmu!(fmu_muscle::fmu::MuscleFmu);
