// Chromium for the browser tests: Debian's build, headless, on a fresh profile, with every
// error the page reports collected so that each test can assert there were none.
import { chromium } from 'playwright-core';

// Without the background-networking flags Chromium keeps calling Google's hosts, which this
// machine's closed network refuses (and logs); --no-sandbox because CI runs as root.
export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];

const EXECUTABLE = process.env.CHROMIUM ?? '/usr/bin/chromium';

// A browser without a profile, for tests that open pages of their own.
export function launchBrowser() {
  return chromium.launch({ executablePath: EXECUTABLE, args: CHROMIUM_ARGS });
}

// One page on a fresh profile in `profileDir` (a persistent context is how playwright takes a
// user-data dir, so no state of an earlier run leaks in). `errors` collects page errors,
// console errors except those `expected(message)` accepts and, when `failureAllowed` is
// given, every failed request it does not allow.
export async function openPage(profileDir, { expected = () => false, failureAllowed } = {}) {
  const context = await chromium.launchPersistentContext(profileDir, {
    executablePath: EXECUTABLE,
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1400, height: 1000 },
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on('pageerror', (error) => errors.push(`page error: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error' && !expected(message)) {
      errors.push(`console error: ${message.text()} (${message.location().url})`);
    }
  });
  if (failureAllowed) {
    page.on('requestfailed', (request) => {
      if (!failureAllowed(request)) {
        errors.push(`request failed: ${request.url()} ${request.failure()?.errorText}`);
      }
    });
  }
  return { context, page, errors };
}

// Start recording every status the first study row shows, in order, as the events arrive;
// `seenStatuses(page)` reads them back.
export async function watchStatuses(page) {
  await page.evaluate(() => {
    window.seenStatuses = [];
    new MutationObserver((changes) => {
      for (const change of changes) {
        const status = change.target.dataset?.status;
        if (status && window.seenStatuses.at(-1) !== status) window.seenStatuses.push(status);
      }
    }).observe(document.querySelector('#study-rows'), {
      subtree: true, childList: true, attributes: true, attributeFilter: ['data-status'],
    });
  });
}

export function seenStatuses(page) {
  return page.evaluate(() => window.seenStatuses);
}

// Wait until the first study row shows `succeeded`.
export function rowSucceeded(page, timeout) {
  return page.waitForFunction(
    () => document.querySelector('#study-rows tr')?.dataset.status === 'succeeded',
    null,
    { timeout },
  );
}
