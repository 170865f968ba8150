//! Bad input and every other error answer: each a 4xx RFC 9457 problem naming the field,
//! and the stored studies untouched.

use serde_json::{Value, json};

use crate::planted::Planted;
use crate::support::{
    AppOptions, TestApp, direct_result, parse, small_study, spawn_app, spawn_app_with,
};
use metrodyn::sim::car::vehicle::VehicleParams;

/// Submit `body` and assert a problem of `status` naming `field`.
async fn refused(app: &TestApp, body: &str, status: u16, field: &str) -> Value {
    let reply = app.post_raw("/v1/studies", body.to_string()).await;
    let problem = reply.assert_problem(status, Some(field));
    assert_eq!(problem["instance"], "/v1/studies");
    problem
}

#[tokio::test]
async fn bad_studies_are_refused_by_field_and_store_nothing() {
    let app = spawn_app();
    let kept = app.submit_ok(&small_study()).await;
    let before = app.wait_succeeded(&kept).await;

    // Not JSON at all: 400, the whole body.
    let malformed = refused(&app, "{\"speeds_kmh\": [60,", 400, "").await;
    assert_eq!(malformed["errors"][0]["field"], "");
    refused(&app, "", 400, "").await;
    // NaN is not JSON either.
    refused(
        &app,
        r#"{"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": NaN}}}"#,
        400,
        "",
    )
    .await;
    // Well-formed, but values that cannot be used: 422 naming the field.
    let cases: Vec<(Value, &str)> = vec![
        (json!({"speeds_kmh": "fast"}), "speeds_kmh"),
        (json!({"samples": "many"}), "samples"),
        (json!({"speeds_kmh": []}), "speeds_kmh"),
        (
            json!({"speeds_kmh": (1..=60).collect::<Vec<_>>()}),
            "speeds_kmh",
        ),
        (json!({"speeds_kmh": [60, -80]}), "speeds_kmh[1]"),
        (json!({"warmup_s": 1e9}), "warmup_s"),
        (json!({"dt_s": 0}), "dt_s"),
        (json!({"samples": 1_000_000_000u64}), "samples"),
        (json!({"realizations": 200}), "realizations"),
        (
            json!({"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": -1}}}),
            "body.mass",
        ),
        (
            json!({"vehicle": {"preset": "metro-81-717", "overrides": {"body.mass": 0}}}),
            "body.mass",
        ),
        (
            json!({"vehicle": {"preset": "no-such-car"}}),
            "vehicle.preset",
        ),
        (json!({"variants": ["hovercraft"]}), "variants"),
    ];
    for (body, field) in cases {
        let problem = refused(&app, &body.to_string(), 422, field).await;
        assert_eq!(
            problem["type"], "urn:metrodyn:problem:invalid-study",
            "{body}"
        );
    }
    // Unknown fields are errors, not silently ignored.
    let unknown = refused(&app, r#"{"speedz_kmh": [60]}"#, 422, "").await;
    assert!(
        unknown["detail"].as_str().unwrap().contains("speedz_kmh"),
        "{unknown}"
    );

    assert_eq!(
        app.all_ids().await,
        vec![kept.clone()],
        "nothing else was stored"
    );
    assert_eq!(
        app.study(&kept).await,
        before,
        "the stored study is untouched"
    );
}

#[tokio::test]
async fn a_body_over_the_limit_is_refused_with_413() {
    let app = spawn_app();
    // Valid JSON (a study padded with whitespace) just over the 8 MiB default limit.
    let mut body = " ".repeat(8 << 20);
    body.push_str("{}");
    let reply = app.post_raw("/v1/studies", body).await;
    reply.assert_problem(413, None);
    assert!(app.all_ids().await.is_empty());
}

#[tokio::test]
async fn a_bad_idempotency_key_is_refused() {
    let app = spawn_app();
    let long = "k".repeat(300);
    app.submit_with_key(&small_study(), &long)
        .await
        .assert_problem(400, Some("Idempotency-Key"));
    assert!(app.all_ids().await.is_empty());
}

#[tokio::test]
async fn unknown_ids_presets_and_routes_are_404_problems() {
    let app = spawn_app();
    let unknown = "019a2b3c-4d5e-7f60-8a9b-0c1d2e3f4a5b";
    for path in [
        format!("/v1/studies/{unknown}"),
        format!("/v1/studies/{unknown}/results"),
        format!("/v1/studies/{unknown}/power"),
        format!("/v1/studies/{unknown}/events"),
        "/v1/studies/not-a-uuid".to_string(),
        "/v1/presets/no-such-car".to_string(),
        "/v1/nothing-here".to_string(),
    ] {
        let problem = app.get(&path).await.assert_problem(404, None);
        assert_eq!(problem["instance"], path.as_str());
    }
    let cancel = app
        .post_raw(&format!("/v1/studies/{unknown}/cancel"), "")
        .await;
    cancel.assert_problem(404, Some("id"));
    app.get("/v1/presets/no-such-car")
        .await
        .assert_problem(404, Some("name"));
}

#[tokio::test]
async fn a_wrong_method_is_a_405_problem_with_allow() {
    let app = spawn_app();
    let reply = app
        .client
        .delete(app.url("/v1/studies"))
        .send()
        .await
        .unwrap();
    let allow = reply.headers()["allow"].to_str().unwrap().to_string();
    let reply = crate::support::reply(reply).await;
    reply.assert_problem(405, None);
    assert!(allow.contains("GET") && allow.contains("POST"), "{allow}");
    let detail = reply.json()["detail"].as_str().unwrap().to_string();
    assert!(detail.contains("POST"), "{detail}");
}

#[tokio::test]
async fn bad_list_parameters_are_named() {
    let app = spawn_app();
    for (query, field) in [
        ("limit=0", "limit"),
        ("limit=1000", "limit"),
        ("limit=ten", "limit"),
        ("cursor=%24%24", "cursor"),
        ("status=sleeping", "status"),
        ("colour=red", "query"),
    ] {
        app.get(&format!("/v1/studies?{query}"))
            .await
            .assert_problem(400, Some(field));
    }
}

#[tokio::test]
async fn numbers_beyond_physical_bounds_are_refused_by_field() {
    let app = spawn_app();
    let cases: Vec<(Value, &str)> = vec![
        (
            json!({"track": {"kind": "harmonic", "amplitude_m": 1e150, "wavelength_m": 10}}),
            "track.amplitude_m",
        ),
        (
            json!({"track": {"variance_mm2": 1e300}}),
            "track.variance_mm2",
        ),
        (json!({"track": {"mean_mm": 1e300}}), "track.mean_mm"),
        (
            json!({"track": {"kind": "bump", "height_m": 1e300, "length_m": 3}}),
            "track.height_m",
        ),
        (
            json!({"track": {"kind": "measured", "spacing_m": 0.1,
                "left_m": [0, 1e300, 0], "right_m": [0, 0, 0]}}),
            "track.left_m[1]",
        ),
        (
            json!({"track": {"components": [{"alpha_rad_m": 1e300, "omega_rad_m": 0, "a": 1}]}}),
            "track.components[0].alpha_rad_m",
        ),
    ];
    for (body, field) in cases {
        let problem = refused(&app, &body.to_string(), 422, field).await;
        let reason = problem["errors"][0]["reason"].as_str().unwrap();
        assert!(reason.contains("within"), "{reason}");
    }
    assert!(app.all_ids().await.is_empty());
}

/// A runner whose results carry a NaN, as a model pushed outside floating point would.
fn nan_runner() -> metrodyn::worker::Runner {
    std::sync::Arc::new(
        |plan: &metrodyn::sim::Plan, index: usize, _: &metrodyn::sim::Cancel| {
            let mut result = plan.run_piece(index)?;
            if let Some(c1) = result.indicators.get_mut("C1") {
                c1.value = f64::NAN;
            }
            Ok(result)
        },
    )
}

/// Every read route of a study, with the status it answered.
async fn read_routes(app: &TestApp, id: &str) -> Vec<(String, u16)> {
    let mut paths: Vec<String> = ["results", "results?format=csv", "power", "report"]
        .iter()
        .map(|r| format!("/v1/studies/{id}/{r}"))
        .collect();
    paths.extend(
        metrodyn::report::PLOT_NAMES
            .iter()
            .map(|n| format!("/v1/studies/{id}/plots/{n}.svg")),
    );
    let mut out = Vec::new();
    for path in paths {
        let status = app.get(&path).await.status.as_u16();
        out.push((path, status));
    }
    out
}

#[tokio::test]
async fn a_result_with_a_non_finite_number_fails_its_study_and_reads_still_answer() {
    let app = spawn_app_with(AppOptions {
        runner: nan_runner(),
        ..AppOptions::default()
    });
    let id = app.submit_ok(&small_study()).await;
    let study = app.wait_final(&id).await;
    assert_eq!(study["status"], "failed", "{study}");
    let detail = study["error"]["detail"].as_str().unwrap();
    assert!(
        detail.contains("non-finite") && detail.contains("indicators.C1.value"),
        "{detail}"
    );
    for (path, status) in read_routes(&app, &id).await {
        assert!(status < 500, "{path} answered {status}");
    }
}

#[tokio::test]
async fn rows_an_earlier_version_stored_never_make_a_read_answer_500() {
    let app = spawn_app();
    let broken = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&broken).await;
    let stale = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&stale).await;
    // What versions before the worker's guard and the track bounds could leave behind: a
    // non-finite number stored as `null`, and a request that no longer validates.
    let db = Planted::open(&app).await;
    db.wait_for_derived(&[&broken, &stale], "results").await;
    db.change(
        "UPDATE pieces SET result = replace(result, '\"value\":', '\"value\":null,\"x\":')
         WHERE CAST(study_id AS TEXT) = ? AND idx = 0",
        &[&broken],
    )
    .await;
    // A row of the first stored format (the bare request, validated again on every read) that
    // today's bounds refuse; rows of the typed format are trusted as written.
    let mut stale_request = small_study();
    stale_request["warmup_s"] = json!(1e9);
    db.change(
        "UPDATE studies SET request = ? WHERE CAST(id AS TEXT) = ?",
        &[&stale_request.to_string(), &stale],
    )
    .await;
    // Those versions stored no derived figures either: the reads derive them from these rows.
    db.change(
        "DELETE FROM derived WHERE CAST(study_id AS TEXT) IN (?, ?)",
        &[&broken, &stale],
    )
    .await;
    db.close().await;

    for (path, status) in read_routes(&app, &broken).await {
        assert!(status < 500, "{path} answered {status}");
    }
    let results = app.get(&format!("/v1/studies/{broken}/results")).await;
    assert_eq!(results.status.as_u16(), 200, "{}", results.text);
    assert_eq!(
        results.json()["partial"],
        true,
        "the unreadable piece is left out"
    );
    for (path, status) in read_routes(&app, &stale).await {
        assert_eq!(status, 409, "{path}");
    }
    app.get(&format!("/v1/studies/{stale}/results"))
        .await
        .assert_problem(409, None);
    assert_eq!(app.study(&stale).await["status"], "succeeded");
}

#[tokio::test]
async fn only_a_json_object_is_a_study() {
    let app = spawn_app();
    for (body, field) in [
        ("[]", ""),
        (r#"[{"preset":"metro-81-717"},["spring"],[60]]"#, ""),
        ("60", ""),
        (r#""{}""#, ""),
        // Positional structs inside the study are refused as well.
        (r#"{"limits":[3.25,0.35,0.2,0.35,0.055,1]}"#, "limits"),
        (r#"{"track":["harmonic",0.001,10]}"#, "track"),
        (
            r#"{"track":{"components":[[1,0,1]]}}"#,
            "track.components[0]",
        ),
    ] {
        let problem = refused(&app, body, 422, field).await;
        assert_eq!(problem["errors"][0]["field"], field, "{body}: {problem}");
    }
    assert!(app.all_ids().await.is_empty());
}

#[tokio::test]
async fn a_key_named_twice_is_a_400_naming_it() {
    let app = spawn_app();
    for (body, field) in [
        (
            r#"{"vehicle":{"preset":"metro-81-717","overrides":{"body.mass":-1,"body.mass":30000}}}"#,
            "vehicle.overrides.body.mass",
        ),
        (r#"{"seed":1,"seed":2}"#, "seed"),
        (
            r#"{"track":{"components":[{"alpha_rad_m":1,"a":1,"a":1,"omega_rad_m":0}]}}"#,
            "track.components[0].a",
        ),
    ] {
        let problem = refused(&app, body, 400, field).await;
        assert_eq!(problem["type"], "urn:metrodyn:problem:duplicate-key");
        assert_eq!(problem["errors"][0]["field"], field);
    }
    assert!(app.all_ids().await.is_empty());
}

#[tokio::test]
async fn a_body_that_is_not_sent_as_json_is_415() {
    let app = spawn_app();
    let post = || app.client.post(app.url("/v1/studies"));
    let multipart = "--x\r\ncontent-disposition: form-data; name=\"study\"\r\n\r\n{}\r\n--x--\r\n";
    let requests = [
        ("none", post().body("{}")),
        (
            "text/plain",
            post().header("content-type", "text/plain").body("{}"),
        ),
        (
            "form",
            post()
                .header("content-type", "application/x-www-form-urlencoded")
                .body("{}"),
        ),
        (
            "multipart",
            post()
                .header("content-type", "multipart/form-data; boundary=x")
                .body(multipart),
        ),
    ];
    for (what, request) in requests {
        let reply = crate::support::reply(request.send().await.unwrap()).await;
        let problem = reply.assert_problem(415, Some("Content-Type"));
        assert_eq!(
            problem["type"], "urn:metrodyn:problem:unsupported-media-type",
            "{what}"
        );
    }
    // With a charset it is still JSON.
    let reply = post()
        .header("content-type", "application/json; charset=utf-8")
        .body(small_study().to_string())
        .send()
        .await
        .unwrap();
    assert_eq!(reply.status().as_u16(), 202);
    assert_eq!(app.all_ids().await.len(), 1);
}

#[tokio::test]
async fn an_over_long_id_is_a_414_problem() {
    let app = spawn_app();
    // 20 kB passes hyper and is refused by the service; 100 kB is refused by hyper itself,
    // whose empty answer the connection rewrites.
    let long = app
        .get(&format!("/v1/studies/{}", "a".repeat(20_000)))
        .await;
    long.assert_problem(414, Some("path"));
    assert!(long.text.len() < 4096, "the path is not echoed whole");
    assert_eq!(long.headers["x-content-type-options"], "nosniff");
    // reqwest (the `http` crate) cannot even build such a URI: spoken over TCP by hand.
    let answer = raw_get(app.addr, &format!("/v1/studies/{}", "a".repeat(100_000))).await;
    let (head, body) = answer.split_once("\r\n\r\n").expect("a head and a body");
    assert!(head.starts_with("HTTP/1.1 414 "), "{head}");
    let head = head.to_ascii_lowercase();
    assert!(
        head.contains("content-type: application/problem+json"),
        "{head}"
    );
    assert!(head.contains("x-content-type-options: nosniff"), "{head}");
    let problem: Value = serde_json::from_str(body).expect("a problem body");
    assert_eq!(problem["status"], 414);
    assert_eq!(problem["errors"][0]["field"], "path");
    // The service still answers afterwards.
    assert_eq!(app.get("/healthz").await.status.as_u16(), 200);
}

/// `GET path` over a fresh TCP connection; the whole answer as text.
async fn raw_get(addr: std::net::SocketAddr, path: &str) -> String {
    use tokio::io::{AsyncReadExt, AsyncWriteExt};
    let mut stream = tokio::net::TcpStream::connect(addr).await.unwrap();
    let request = format!("GET {path} HTTP/1.1\r\nhost: {addr}\r\nconnection: close\r\n\r\n");
    stream.write_all(request.as_bytes()).await.unwrap();
    let mut answer = Vec::new();
    let read = stream.read_to_end(&mut answer);
    tokio::time::timeout(std::time::Duration::from_secs(30), read)
        .await
        .expect("an answer in time")
        .unwrap();
    String::from_utf8_lossy(&answer).into_owned()
}

#[tokio::test]
async fn an_unknown_key_is_a_422_unknown_field_whatever_its_value() {
    let app = spawn_app();
    for (scalar, listed, field) in [
        (r#"{"foo": 1}"#, r#"{"foo": [1]}"#, "foo"),
        (
            r#"{"track": {"foo": 1}}"#,
            r#"{"track": {"foo": [1]}}"#,
            "track",
        ),
    ] {
        let expected = refused(&app, scalar, 422, field).await;
        let problem = refused(&app, listed, 422, field).await;
        assert_eq!(problem["type"], "urn:metrodyn:problem:invalid-study");
        let reason = problem["errors"][0]["reason"].as_str().unwrap();
        assert!(
            reason.starts_with("unknown field `foo`"),
            "{listed}: {problem}"
        );
        assert_eq!(problem["errors"], expected["errors"], "{listed}");
        assert_eq!(problem["detail"], expected["detail"], "{listed}");
    }
    assert!(app.all_ids().await.is_empty());
}

#[tokio::test]
async fn a_stored_study_that_cannot_be_read_is_a_500_naming_it() {
    // One worker: with two, both may see the study final after their last pieces and store
    // its figures twice, the second time after the row below was deleted.
    let app = spawn_app_with(AppOptions {
        workers: 1,
        ..AppOptions::default()
    });
    let id = app.submit_ok(&small_study()).await;
    app.wait_succeeded(&id).await;
    let db = Planted::open(&app).await;
    db.wait_for_derived(&[&id], "results").await;
    // A typed row that lacks what it must hold: no default stands in for it.
    db.change(
        "UPDATE studies SET request = ? WHERE CAST(id AS TEXT) = ?",
        &[r#"{"format":2}"#, &id],
    )
    .await;
    // Without stored figures, the results are derived from that row.
    db.change(
        "DELETE FROM derived WHERE CAST(study_id AS TEXT) = ?",
        &[&id],
    )
    .await;
    db.close().await;
    for path in [
        format!("/v1/studies/{id}"),
        format!("/v1/studies/{id}/results"),
    ] {
        let problem = app.get(&path).await.assert_problem(500, None);
        assert_eq!(
            problem["type"], "urn:metrodyn:problem:corrupt-study",
            "{path}"
        );
        let detail = problem["detail"].as_str().unwrap();
        assert!(detail.contains(&id), "{path}: {detail}");
    }
}

/// The fields a problem names; none has an empty segment (`vehicle..`, `vehicle.`, `..x`).
fn named_fields(problem: &Value) -> Vec<String> {
    let fields: Vec<String> = problem["errors"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|e| e["field"].as_str().expect("a field").to_string())
        .collect();
    for field in &fields {
        let segments = field.split('.').map(|s| s.split('[').next().unwrap_or(s));
        assert!(
            segments.clone().all(|s| !s.is_empty()),
            "{field:?} has an empty segment: {problem}"
        );
    }
    fields
}

/// `vehicle` (issue 26): `{}` is the paper's car, as `{}` is the paper's study, and
/// `{"overrides": …}` the default preset's; a full object that lacks a field, or a vehicle that
/// is no object, is a 422 naming the field, with no empty segment in any path.
#[tokio::test]
async fn an_empty_vehicle_is_the_preset_and_a_bad_one_names_its_field() {
    let app = spawn_app();
    let study = |vehicle: Value| json!({"vehicle": vehicle, "speeds_kmh": [60], "variants": ["spring"], "samples": 4096, "warmup_s": 1});

    let paper = app.submit(&study(json!({}))).await;
    assert_eq!(paper.status.as_u16(), 202, "{}", paper.text);
    let id = paper.json()["id"].as_str().unwrap().to_string();
    let done = app.wait_succeeded(&id).await;
    // The default filled in, as every default is.
    assert_eq!(
        done["request"]["vehicle"],
        json!({"preset": "metro-81-717"})
    );
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let named = study(json!({"preset": "metro-81-717"}));
    assert_eq!(results, direct_result(&named), "{{}} is the preset");

    let lighter = app
        .submit(&study(json!({"overrides": {"body.mass": 30000}})))
        .await;
    assert_eq!(lighter.status.as_u16(), 202, "{}", lighter.text);
    let id = lighter.json()["id"].as_str().unwrap().to_string();
    let done = app.wait_succeeded(&id).await;
    let echoed = &done["request"]["vehicle"];
    assert_eq!(
        echoed,
        &json!({"preset": "metro-81-717", "overrides": {"body.mass": 30000}})
    );
    let results = app.get(&format!("/v1/studies/{id}/results")).await.json();
    let explicit = study(echoed.clone());
    assert_eq!(results, direct_result(&explicit));
    assert_eq!(parse(&explicit).vehicle().body.mass, 30000.0);
    // The mass reached the car: the paper's car has other modes.
    assert_ne!(results["modal"], direct_result(&named)["modal"]);

    let full = serde_json::to_value(VehicleParams::preset("metro-81-717").unwrap()).unwrap();
    let without = |path: &str| {
        let mut vehicle = full.clone();
        let (group, key) = path.rsplit_once('.').map_or(("", path), |(g, k)| (g, k));
        let parent = match group {
            "" => &mut vehicle,
            group => &mut vehicle[group],
        };
        parent
            .as_object_mut()
            .unwrap()
            .remove(key)
            .expect("the field is there");
        vehicle
    };
    for (vehicle, field) in [
        (without("geometry"), "vehicle.geometry"),
        (without("body.mass"), "vehicle.body.mass"),
        (json!(5), "vehicle"),
        (json!("metro-81-717"), "vehicle"),
        (json!(null), "vehicle"),
        (json!({"overrides": {"": 1}}), "vehicle.overrides"),
        (json!({"overrides": {"body..mass": 1}}), "vehicle.overrides"),
        (json!({"preset": "metro-81-717", "a..b": 1}), "vehicle"),
    ] {
        let body = study(vehicle.clone()).to_string();
        let problem = refused(&app, &body, 422, field).await;
        assert_eq!(named_fields(&problem), [field], "{vehicle}: {problem}");
    }
    let missing = refused(
        &app,
        &study(without("geometry")).to_string(),
        422,
        "geometry",
    )
    .await;
    let detail = missing["errors"][0]["reason"].as_str().unwrap();
    assert_eq!(detail, "missing field `geometry`", "{missing}");
}
