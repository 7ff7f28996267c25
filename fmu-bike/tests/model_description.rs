//! modelDescriptions/fes_bike.xml (what ships in the FMU) agrees with the Rust variable table:
//! value references, names, types, causality, variability, start values, units, display
//! units, descriptions, and a complete ModelStructure.

#[test]
fn model_description_matches_the_rust_model() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescriptions/fes_bike.xml");
    fmi2_export::md::assert_matches_file::<fmu_bike::fmu::BikeFmu>(&path);
}
