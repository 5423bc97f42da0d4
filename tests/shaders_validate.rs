//! Every WGSL shader in `shaders/` is parsed and validated by naga (no adapter needed); a file
//! whose first line is `// requires: FILE` is validated with FILE in front, as the host builds it.

#[test]
fn all_shaders_parse_and_validate() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "wgsl") {
            let mut src = std::fs::read_to_string(&path).unwrap();
            if let Some(dep) = src
                .lines()
                .next()
                .and_then(|l| l.strip_prefix("// requires: "))
            {
                let dep = std::fs::read_to_string(dir.join(dep.trim())).unwrap();
                src = dep + &src;
            }
            let module = naga::front::wgsl::parse_str(&src)
                .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
            naga::valid::Validator::new(
                naga::valid::ValidationFlags::all(),
                naga::valid::Capabilities::all(),
            )
            .validate(&module)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
            count += 1;
        }
    }
    assert!(count >= 1, "no shaders found in {}", dir.display());
}
