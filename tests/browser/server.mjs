// Starts the real `metrodyn serve` binary on a free port with a fresh database, as a user
// would run it, so the browser test covers the embedded assets and the real API.
import { execFileSync, spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join } from 'node:path';

const STARTUP_MS = 30_000;

function binaryOf(root) {
  const binary = process.env.METRODYN_BIN ?? join(root, 'target/debug/metrodyn');
  if (!existsSync(binary)) {
    throw new Error(`${binary} does not exist: run \`cargo build\` first (or set METRODYN_BIN)`);
  }
  return binary;
}

// `metrodyn keys create` on the test's database, as an operator runs it: the token is the
// last line of its standard output.
export function createKey({ root, databaseDir, name, scopes }) {
  const out = execFileSync(binaryOf(root), [
    'keys', 'create', '--database', join(databaseDir, 'metrodyn.db'), '--name', name,
    '--scopes', scopes,
  ], { encoding: 'utf8' });
  return out.trim().split('\n').at(-1);
}

export async function startServer({ root, databaseDir }) {
  const binary = binaryOf(root);
  const child = spawn(
    binary,
    ['serve', '--database', join(databaseDir, 'metrodyn.db'), '--bind', '127.0.0.1:0',
      '--workers', '2'],
    { cwd: root, stdio: ['ignore', 'pipe', 'pipe'], env: { ...process.env, RUST_LOG: 'warn' } },
  );
  // Kept to explain a failure: the server logs to stderr.
  let log = '';
  child.stderr.on('data', (chunk) => { log = (log + chunk).slice(-20_000); });

  const url = await new Promise((resolve, reject) => {
    let out = '';
    const timer = setTimeout(() => {
      reject(new Error(`no "listening on" line within ${STARTUP_MS} ms; stderr:\n${log}`));
    }, STARTUP_MS);
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const match = /listening on (http:\/\/\S+)/.exec(out);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    child.on('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(`the server exited (${code ?? signal}) before listening; stderr:\n${log}`));
    });
  });

  return {
    url,
    log: () => log,
    // SIGTERM is the graceful shutdown the service handles; waiting for the exit keeps the
    // database file free before it is removed.
    async stop() {
      if (child.exitCode !== null || child.signalCode !== null) return;
      const exited = new Promise((resolve) => child.once('exit', resolve));
      child.kill('SIGTERM');
      const timer = setTimeout(() => child.kill('SIGKILL'), 10_000);
      await exited;
      clearTimeout(timer);
    },
  };
}
