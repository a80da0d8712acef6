// Headless Chromium for browser tests: Debian's /usr/bin/chromium driven by
// playwright-core (never a downloaded browser), WebGL2 through SwiftShader.
// Playwright refuses --user-data-dir as an argument, so each launch gets a fresh
// profile directory through launchPersistentContext, removed again on close.
import { chromium } from 'playwright-core';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import path from 'node:path';

export const chromiumPath = process.env.MERIAN_CHROMIUM || '/usr/bin/chromium';

export const chromiumArgs = [
  '--no-sandbox',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

// Returns a playwright BrowserContext; context.close() also removes the profile dir.
// options: {viewport, args (extra), headless} — anything else goes to playwright.
export async function launchBrowser(options = {}) {
  const { args = [], ...rest } = options;
  const profile = await mkdtemp(path.join(tmpdir(), 'merian-chromium-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath,
      headless: true,
      args: [...chromiumArgs, ...args],
      viewport: { width: 1024, height: 768 },
      ...rest,
    });
  } catch (err) {
    await rm(profile, { recursive: true, force: true });
    throw err;
  }
  const close = context.close.bind(context);
  let closed = null;
  context.close = async (...a) => {
    if (!closed) {
      closed = (async () => {
        try { await close(...a); } finally {
          await rm(profile, { recursive: true, force: true });
        }
      })();
    }
    return closed;
  };
  context.profileDir = profile;
  return context;
}

// Collects console errors and page errors of a page, for "no console errors" checks.
export function collectPageErrors(page) {
  const errors = [];
  page.on('console', (msg) => {
    if (msg.type() === 'error') errors.push(`console: ${msg.text()}`);
  });
  page.on('pageerror', (err) => errors.push(`pageerror: ${err.message}`));
  return errors;
}
