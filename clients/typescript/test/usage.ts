// Not run: `tsc --noEmit` checks that the hand-written types of index.d.ts fit the generated
// ones of schema.d.ts and read as a caller would write them.
import { Metrodyn, ProblemError, type Study } from "metrodyn-client";

export async function example(baseUrl: string): Promise<number> {
  const api = new Metrodyn(baseUrl, { token: "secret" });
  const study: Study = await api.submit({ speeds_kmh: [60, 80], seed: 7 });
  const ended = await api.wait(study.id, {
    onProgress: (s) => console.log(s.status, s.progress.percent),
  });
  const results = await api.results(ended.id);
  const csv: string = await api.csv(ended.id);
  const svg: string = await api.plot(ended.id, "smoothness.svg");
  // @ts-expect-error: not a chart of the document
  await api.plot(ended.id, "no-such.svg");
  try {
    await api.submit({ speeds_kmh: [-5] });
  } catch (e) {
    if (e instanceof ProblemError) return e.status;
  }
  return results.power_curve.length + csv.length + svg.length;
}
