//! Statements on a PostgreSQL server's `postgres` database (creating and dropping the
//! databases of tests), shared with `benches/throughput.rs`, which includes this file.

/// Run one statement on the server's `postgres` database.
pub fn admin(server: &str, statement: String) {
    use sqlx::Connection;
    let url = format!("{server}/postgres");
    on_own_runtime(async move {
        let mut conn = sqlx::PgConnection::connect(&url)
            .await
            .unwrap_or_else(|e| panic!("connecting to {url}: {e}"));
        sqlx::raw_sql(sqlx::AssertSqlSafe(statement.clone()))
            .execute(&mut conn)
            .await
            .unwrap_or_else(|e| panic!("{statement}: {e}"));
        let _ = conn.close().await;
    })
}

/// Run `work` to its end on a runtime and a thread of its own: callers include `Drop`, which
/// may run inside a test's runtime, where blocking on another future is refused.
pub fn on_own_runtime<T: Send + 'static>(
    work: impl std::future::Future<Output = T> + Send + 'static,
) -> T {
    std::thread::spawn(move || {
        tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime")
            .block_on(work)
    })
    .join()
    .expect("the PostgreSQL statement")
}
