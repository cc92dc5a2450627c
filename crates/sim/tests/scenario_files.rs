//! The example scenario files of the repository load, validate and round-trip.

use sslplan_sim::ScenarioFile;
use std::path::PathBuf;

#[test]
fn example_scenario_files_load_and_round_trip() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("json") {
            continue;
        }
        let s = ScenarioFile::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let text = serde_json::to_string(&ScenarioFile::from_scenario(&s).unwrap()).unwrap();
        assert_eq!(
            ScenarioFile::parse(&text, "again").unwrap(),
            s,
            "{}",
            path.display()
        );
        n += 1;
    }
    assert!(n >= 3, "expected the example files in {}", dir.display());
}
