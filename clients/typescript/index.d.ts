// The types of index.js (written by hand beside it); the API's own are generated in schema.d.ts.
import type { Client } from "openapi-fetch";
import type { components, paths } from "./schema.js";

export type { components, paths } from "./schema.js";

type Schemas = components["schemas"];
export type Study = Schemas["StudyResource"];
export type StudyRequest = Schemas["StudyRequest"];
export type StudyResult = Schemas["StudyResult"];
export type StudyStatus = Schemas["StudyStatus"];
export type Problem = Schemas["Problem"];
export type FieldError = Schemas["FieldError"];
export type PlotName = paths["/v1/studies/{id}/plots/{plot}"]["get"]["parameters"]["path"]["plot"];
export type PlotQuery = NonNullable<paths["/v1/studies/{id}/plots/{plot}"]["get"]["parameters"]["query"]>;

/** The statuses after which a study does not change any more. */
export declare const FINAL: readonly StudyStatus[];

/** An error answer of the service: its problem details (RFC 9457). */
export declare class ProblemError extends Error {
  constructor(status: number, problem: unknown);
  readonly status: number;
  readonly type: string;
  readonly title: string;
  readonly detail: string;
  readonly instance: string | null;
  readonly errors: FieldError[];
  /** The first field the problem names, or null when it names none. */
  readonly field: string | null;
}

export interface MetrodynOptions {
  /** An API key, sent as `Authorization: Bearer <token>`. */
  token?: string;
  /** A fetch of your own (the global one by default). */
  fetch?: typeof globalThis.fetch;
}

export interface WaitOptions {
  /** Called after every poll, the last one included, with the study (status, progress). */
  onProgress?: (study: Study) => void;
  intervalMs?: number;
  timeoutMs?: number;
}

export declare class Metrodyn {
  constructor(baseUrl: string, options?: MetrodynOptions);
  /** The openapi-fetch client, typed by the OpenAPI document, for every other route. */
  readonly client: Client<paths>;
  submit(study: StudyRequest, options?: { idempotencyKey?: string }): Promise<Study>;
  study(id: string): Promise<Study>;
  wait(id: string, options?: WaitOptions): Promise<Study>;
  results(id: string): Promise<StudyResult>;
  csv(id: string): Promise<string>;
  plot(id: string, name: PlotName, query?: PlotQuery): Promise<string>;
}
