//! The SQL migrations of both backends, embedded at build time (see build.rs for why not
//! sqlx's `migrate!`). The checksum sqlx records for each applied migration is the SHA-384
//! of its text, computed here exactly as the macro computes it, so a database migrated by
//! either reads as up to date by the other.

use std::borrow::Cow;

use sqlx::SqlSafeStr;
use sqlx::migrate::{Migration, MigrationType, Migrator};

/// One migration file, as build.rs found it.
pub(super) struct Embedded {
    version: i64,
    description: &'static str,
    sql: &'static str,
}

include!(concat!(env!("OUT_DIR"), "/migrations.rs"));

/// The migrator of migrations/sqlite.
pub(super) fn sqlite() -> Migrator {
    migrator(SQLITE)
}

/// The migrator of migrations/postgres.
pub(super) fn postgres() -> Migrator {
    migrator(POSTGRES)
}

fn migrator(files: &'static [Embedded]) -> Migrator {
    Migrator::with_migrations(files.iter().map(migration).collect())
}

fn migration(file: &'static Embedded) -> Migration {
    Migration::new(
        file.version,
        Cow::Borrowed(file.description),
        MigrationType::Simple,
        file.sql.into_sql_str(),
        // sqlx's marker for a migration that must run outside a transaction.
        file.sql.starts_with("-- no-transaction"),
    )
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    /// What sqlx's `migrate!` would embed: its own reading of the directory.
    fn as_sqlx_reads(dir: &str) -> Vec<Migration> {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
        sqlx::migrate::resolve_blocking(&root)
            .expect("the migrations directory resolves")
            .into_iter()
            .map(|(migration, _)| migration)
            .collect()
    }

    fn assert_same(ours: Migrator, dir: &str) {
        let theirs = as_sqlx_reads(dir);
        let ours: Vec<&Migration> = ours.iter().collect();
        assert_eq!(ours.len(), theirs.len(), "{dir}: every file embedded");
        for (a, b) in ours.iter().zip(&theirs) {
            assert_eq!(a.version, b.version, "{dir}");
            assert_eq!(a.description, b.description, "{dir}: {}", b.version);
            assert_eq!(a.migration_type, b.migration_type, "{dir}: {}", b.version);
            assert_eq!(a.checksum, b.checksum, "{dir}: {}", b.version);
            assert_eq!(a.no_tx, b.no_tx, "{dir}: {}", b.version);
        }
    }

    #[test]
    fn the_embedded_migrations_are_the_ones_sqlx_would_embed() {
        assert_same(sqlite(), "migrations/sqlite");
        assert_same(postgres(), "migrations/postgres");
    }
}
