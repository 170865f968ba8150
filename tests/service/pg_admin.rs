//! Statements on a PostgreSQL server's `postgres` database (creating and dropping the
//! databases of tests), shared with `benches/throughput.rs`, which includes this file.

/// Run one statement on the server's `postgres` database, on a runtime of its own (callers
/// include `Drop`, which may run inside a test's runtime).
pub fn admin(server: &str, statement: String) {
    use sqlx::Connection;
    let url = format!("{server}/postgres");
    std::thread::spawn(move || {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime");
        runtime.block_on(async {
            let mut conn = sqlx::PgConnection::connect(&url)
                .await
                .unwrap_or_else(|e| panic!("connecting to {url}: {e}"));
            sqlx::raw_sql(sqlx::AssertSqlSafe(statement.clone()))
                .execute(&mut conn)
                .await
                .unwrap_or_else(|e| panic!("{statement}: {e}"));
            let _ = conn.close().await;
        });
    })
    .join()
    .expect("the PostgreSQL admin statement");
}
