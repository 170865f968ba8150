//! Embeds the SQL migrations (migrations/sqlite, migrations/postgres) in the binary.
//!
//! sqlx's `migrate!` macro does the same, but it needs sqlx's `macros` feature, whose proc
//! macro links a second, host-side copy of sqlx-core, sqlx-sqlite, sqlx-postgres and
//! SQLite's C source: about a minute of a cold build on two cores (issue 11). This script
//! lists the files; src/store/migrations.rs turns them into sqlx migrations exactly as the
//! macro would (a test there checks it against sqlx's own reading of the directories).

use std::{env, fs, path::Path};

fn main() {
    let out = Path::new(&env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("migrations.rs");
    let mut code = String::new();
    for (name, dir) in [("SQLITE", "migrations/sqlite"), ("POSTGRES", "migrations/postgres")] {
        println!("cargo:rerun-if-changed={dir}");
        code.push_str(&format!("pub(super) const {name}: &[Embedded] = &[\n"));
        for (version, description, path) in files(dir) {
            code.push_str(&format!(
                "    Embedded {{ version: {version}, description: {description:?}, sql: include_str!({path:?}) }},\n"
            ));
        }
        code.push_str("];\n");
    }
    fs::write(out, code).expect("OUT_DIR is writable");
}

/// `<version>_<description>.sql` files of `dir`, by version, as sqlx names them.
fn files(dir: &str) -> Vec<(i64, String, String)> {
    let root = Path::new(&env::var("CARGO_MANIFEST_DIR").expect("cargo sets it")).join(dir);
    let mut found = Vec::new();
    for entry in fs::read_dir(&root).unwrap_or_else(|e| panic!("{}: {e}", root.display())) {
        let path = entry.expect("a readable directory").path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let Some(stem) = name.strip_suffix(".sql") else { continue };
        let (version, description) = stem
            .split_once('_')
            .unwrap_or_else(|| panic!("{name}: expected <VERSION>_<DESCRIPTION>.sql"));
        let version: i64 = version
            .parse()
            .unwrap_or_else(|_| panic!("{name}: the version must be an integer"));
        found.push((version, description.replace('_', " "), path.display().to_string()));
    }
    found.sort();
    found
}
