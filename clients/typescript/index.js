// A few calls on top of openapi-fetch and the types generated from the OpenAPI document
// (schema.d.ts): submit a study, wait for its end with a progress callback, fetch its
// results, CSV and charts; every 4xx or 5xx problem thrown as a ProblemError. Written by
// hand (its types are in index.d.ts); .ci/clients regenerates only schema.d.ts.
import createClient from "openapi-fetch";

/** The statuses after which a study does not change any more. */
export const FINAL = Object.freeze(["succeeded", "failed", "cancelled"]);

/** An error answer of the service: its problem details (RFC 9457). */
export class ProblemError extends Error {
  constructor(status, problem) {
    const body = problem && typeof problem === "object" ? problem : { detail: String(problem ?? "") };
    super(`${status} ${body.title ?? "Error"}: ${body.detail ?? ""}`);
    this.name = "ProblemError";
    this.status = status;
    this.type = body.type ?? "about:blank";
    this.title = body.title ?? "";
    this.detail = body.detail ?? "";
    this.instance = body.instance ?? null;
    this.errors = Array.isArray(body.errors) ? body.errors : [];
    // The first field the problem names, or null when it names none.
    this.field = this.errors.length > 0 ? this.errors[0].field : null;
  }
}

/** The data of an openapi-fetch answer, or its problem thrown. */
function unwrap({ data, error, response }) {
  if (!response.ok) {
    throw new ProblemError(response.status, error);
  }
  return data;
}

const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/** The service at `baseUrl`; with `token`, every request carries it as a bearer key. */
export class Metrodyn {
  constructor(baseUrl, { token, fetch } = {}) {
    const headers = token ? { Authorization: `Bearer ${token}` } : {};
    this.client = createClient({ baseUrl, headers, ...(fetch ? { fetch } : {}) });
  }

  /** Submit a study document (as `metrodyn run` reads it); the queued study. */
  async submit(study, { idempotencyKey } = {}) {
    const headers = idempotencyKey ? { "Idempotency-Key": idempotencyKey } : {};
    return unwrap(await this.client.POST("/v1/studies", { body: study, headers }));
  }

  async study(id) {
    return unwrap(await this.client.GET("/v1/studies/{id}", { params: { path: { id } } }));
  }

  /**
   * Poll GET /v1/studies/{id} until the study has ended; the ended study. `onProgress` is
   * called after every poll, the last one included, with the study resource (its `status`
   * and `progress`: pieces_done, pieces_running, pieces_total, percent). A failed study is
   * returned, not thrown: its `error` holds the problem. Past `timeoutMs`, an Error.
   */
  async wait(id, { onProgress, intervalMs = 500, timeoutMs } = {}) {
    const deadline = timeoutMs === undefined ? Infinity : Date.now() + timeoutMs;
    for (;;) {
      const study = await this.study(id);
      onProgress?.(study);
      if (FINAL.includes(study.status)) {
        return study;
      }
      if (Date.now() > deadline) {
        throw new Error(`study ${id} still ${study.status} after ${timeoutMs} ms`);
      }
      await sleep(intervalMs);
    }
  }

  /** The results as their JSON document. */
  async results(id) {
    return unwrap(await this.client.GET("/v1/studies/{id}/results", { params: { path: { id } } }));
  }

  /** The results as CSV: one row per speed and variant, units in the header. */
  async csv(id) {
    const params = { path: { id }, query: { format: "csv" } };
    return unwrap(await this.client.GET("/v1/studies/{id}/results", { params, parseAs: "text" }));
  }

  /** One chart as SVG text (`name` such as "smoothness.svg", `query` as in docs/results.md). */
  async plot(id, name, query = {}) {
    const params = { path: { id, plot: name }, query };
    return unwrap(await this.client.GET("/v1/studies/{id}/plots/{plot}", { params, parseAs: "text" }));
  }
}
