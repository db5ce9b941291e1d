// Issue 17: the operator dashboard end to end in headless Chromium (Debian
// chromium, driven by playwright-core from web/package-lock.json).
//
//   node tests/browser/dashboard_e2e.mjs OGNS_BINARY OUT_DIR
//
// Starts `ogns serve --demo` on a fresh database and a free loopback port,
// with a viewer and an admin token beside the demo's operator token, then:
//   1. every page loads with no console error or page error (viewer and operator: all pages; admin: the audit log);
//   2. the DOM shows the demo's data: satellite, flyby and window counts equal the API's;
//   3. a viewer sees no approve button, and its forged POST .../approve is refused (403);
//   4. the operator approves the draft schedule in the page and the API shows it approved;
//   5. the audit page (admin) lists that approval; viewers and operators see no audit link;
//   6. every control is labelled, Tab reaches the navigation, times are ISO 8601 UTC
//      (the browser runs in TZ=America/New_York to prove the zone does not leak in);
//   7. page load of the overview and schedule pages on the untouched demo (navigation start -> data on screen,
//      performance mark 'ogns-ready:<page>'), median of 5 loads each (OGNS_DASH_PERF_RUNS), written to
//      OUT_DIR/dashboard-perf.json; screenshots OUT_DIR/dashboard-<page>.png.
// Exit 77 (CTest: skipped) when chromium or playwright-core is missing.
import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const src = path.resolve(here, '../..');
const [ogns, outDir = '.'] = process.argv.slice(2);
const CHROMIUM = process.env.OGNS_CHROMIUM || '/usr/bin/chromium';
if (!ogns) { console.error('usage: dashboard_e2e.mjs OGNS_BINARY OUT_DIR'); process.exit(2); }
if (!fs.existsSync(CHROMIUM)) { console.log(`SKIP: ${CHROMIUM} missing (Debian chromium; deploy/install-deps.sh installs it)`); process.exit(77); }
let chromium;
try {
  ({ chromium } = createRequire(path.join(src, 'web/package.json'))('playwright-core'));
} catch {
  console.log('SKIP: playwright-core missing (run: npm ci --prefix web, or deploy/install-deps.sh)');
  process.exit(77);
}
const PAGES = ['overview', 'track', 'schedule', 'od', 'jobs', 'attitude', 'audit'];
const failures = [];
const started = Date.now();
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${((Date.now() - started) / 1000).toFixed(1).padStart(5)} s  ${what}`);
  if (!ok) failures.push(what);
};

// ---- the daemon -------------------------------------------------------------
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'ogns_dash.'));
const db = path.join(work, 'ogns.db');
const tokenOf = (role) => execFileSync(ogns, ['token', 'create', '--db', db, '--role', role, '--name', `e2e-${role}`],
  { stdio: ['ignore', 'pipe', 'ignore'] }).toString().trim().split('\n').pop();
const tokens = { viewer: tokenOf('viewer'), admin: tokenOf('admin') };
let daemon = null, base = null;
for (let attempt = 0; attempt < 5 && !base; ++attempt) {
  const port = 20000 + Math.floor(Math.random() * 20000);
  const log = fs.openSync(path.join(work, 'serve.out'), 'w');
  daemon = spawn(ogns, ['serve', '--db', db, '--port', String(port), '--demo', '--log-level', 'warn'], { stdio: ['ignore', log, log] });
  for (let i = 0; i < 300; ++i) {
    await new Promise((r) => setTimeout(r, 200));
    if (daemon.exitCode !== null) break;
    try { if ((await fetch(`http://127.0.0.1:${port}/v1/health`)).ok) { base = `http://127.0.0.1:${port}`; break; } } catch { /* not yet */ }
  }
  if (!base) { daemon.kill(); if (!/address already in use/i.test(fs.readFileSync(path.join(work, 'serve.out'), 'utf8'))) break; }
}
const stop = () => { if (daemon && daemon.exitCode === null) daemon.kill('SIGTERM'); fs.rmSync(work, { recursive: true, force: true }); };
if (!base) { console.error(fs.readFileSync(path.join(work, 'serve.out'), 'utf8')); stop(); process.exit(1); }
tokens.operator = fs.readFileSync(path.join(work, 'demo/token'), 'utf8').trim();
const apiGet = async (p, role = 'operator') => (await fetch(base + p, { headers: { Authorization: `Bearer ${tokens[role]}` } })).json();
const apiPost = async (p, body, role = 'operator') => fetch(base + p, { method: 'POST', body: JSON.stringify(body),
  headers: { Authorization: `Bearer ${tokens[role]}`, 'Content-Type': 'application/json' } });

let browser;
try {
  // ---- what the API says ------------------------------------------------------
  const sats = await apiGet('/v1/satellites');
  const schedId = (await apiGet('/v1/schedules')).items[0].id;
  const sched = await apiGet(`/v1/schedules/${schedId}`);
  const nWindows = sched.windows.length;
  const nFlybys = sched.windows.reduce((n, w) => n + w.reasons.length, 0);
  check(sched.status === 'draft' && nWindows > 0 && nFlybys > 0, `API: draft schedule #${schedId} with ${nFlybys} flybys in ${nWindows} windows`);
  const root = await fetch(`${base}/`);
  check(root.ok && /text\/html/.test(root.headers.get('content-type')) && root.headers.get('etag'), 'GET / serves the dashboard with an ETag');
  const again = await fetch(`${base}/`, { headers: { 'If-None-Match': root.headers.get('etag') } });
  check(again.status === 304, 'GET / with its ETag answers 304');
  const api404 = await fetch(`${base}/v1/no-such-route`);
  check(api404.status === 404 && (await api404.json()).error, 'unknown /v1 path: the API\'s JSON 404');

  // ---- the browser -------------------------------------------------------------
  // launch() gives Chromium a new empty profile directory of its own (--user-data-dir is its to set).
  browser = await chromium.launch({
    executablePath: CHROMIUM,
    env: { ...process.env, TZ: 'America/New_York' },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
  const contexts = [];
  const openAs = async (role) => {
    const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, timezoneId: 'America/New_York' });
    contexts.push(context);
    const page = await context.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    // ERR_ABORTED: the test's own reload cancelled a request in flight, not a failure of the page.
    page.on('requestfailed', (r) => { if (r.failure()?.errorText !== 'net::ERR_ABORTED') errors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`); });
    // Nothing may leave this daemon.
    page.on('request', (r) => { if (!r.url().startsWith(base) && !r.url().startsWith('data:')) errors.push(`outside request: ${r.url()}`); });
    await page.goto(`${base}/`);
    await page.getByLabel('API token').fill(tokens[role]);
    await page.getByRole('button', { name: 'Sign in' }).click();
    await page.waitForSelector('[data-testid=who]');
    await page.waitForSelector('#page[data-ready="1"]');
    return { page, errors };
  };
  const visit = async (page, name) => {
    await page.evaluate((n) => { location.hash = `#/${n}`; }, name);
    await page.waitForSelector(`#page[data-page="${name}"][data-ready="1"]`, { timeout: 20000 });
  };
  const labelProblems = (page) => page.evaluate(() => [...document.querySelectorAll('input, select, button, progress, textarea')]
    .filter((el) => !el.closest('[hidden]') && el.type !== 'hidden')
    .filter((el) => !(el.labels && el.labels.length) && !el.getAttribute('aria-label') && !(el.tagName === 'BUTTON' && el.textContent.trim()))
    .map((el) => el.outerHTML.slice(0, 80)));

  // Viewer: every page loads; no approve button; a forged approve is refused.
  const viewer = await openAs('viewer');
  for (const name of PAGES) await visit(viewer.page, name);
  check(viewer.errors.length === 0, `viewer: ${PAGES.length} pages, no console errors ${viewer.errors.join(' | ')}`);
  check(!(await viewer.page.locator('a[data-page=audit]').isVisible()), 'viewer: no audit-log link');
  await visit(viewer.page, 'schedule');
  check((await viewer.page.locator('#approve').count()) === 0 || !(await viewer.page.locator('#approve').isVisible()),
    'viewer: no approve button on the draft schedule');
  const forged = await viewer.page.evaluate(async ([id, t]) => (await fetch(`/v1/schedules/${id}/approve`,
    { method: 'POST', headers: { Authorization: `Bearer ${t}` } })).status, [schedId, tokens.viewer]);
  check(forged === 403, `viewer: forged POST /v1/schedules/${schedId}/approve refused (${forged})`);
  check((await apiGet(`/v1/schedules/${schedId}`)).status === 'draft', 'API: the schedule is still a draft');

  // Operator: the demo's data in the DOM, screenshots, keyboard, labels, approval.
  const op = await openAs('operator');
  const p = op.page;
  // Page load on the demo as `make run` leaves it (before this test adds plans and jobs).
  const loadPerCore = os.loadavg()[0] / os.cpus().length;
  const perfRuns = Number(process.env.OGNS_DASH_PERF_RUNS || 5);  // more for bench/RESULTS.md
  // Page load: a fresh navigation (signed in: the token is in this tab's sessionStorage).
  const perf = {};
  for (const name of ['overview', 'schedule']) {
    const ms = [];
    for (let i = 0; i < perfRuns; ++i) {
      await p.goto(`${base}/#/${name}`);
      await p.waitForSelector(`#page[data-page="${name}"][data-ready="1"]`);
      await p.reload();
      await p.waitForSelector(`#page[data-page="${name}"][data-ready="1"]`);
      ms.push(await p.evaluate((n) => {
        const mark = performance.getEntriesByName(`ogns-ready:${n}`)[0];
        const nav = performance.getEntriesByType('navigation')[0];
        return { ready: mark.startTime, dom_content_loaded: nav.domContentLoadedEventEnd, load: nav.loadEventEnd };
      }, name));
    }
    const med = (k) => ms.map((m) => m[k]).sort((a, b) => a - b)[Math.floor(ms.length / 2)];
    perf[name] = { runs: ms.length, ready_ms_median: +med('ready').toFixed(1), ready_ms_max: +Math.max(...ms.map((m) => m.ready)).toFixed(1),
      dom_content_loaded_ms_median: +med('dom_content_loaded').toFixed(1), load_event_ms_median: +med('load').toFixed(1) };
    // The 300 ms target (issue 17) holds on a machine with a core to spare; when other work keeps
    // every core busy the figure is recorded, not judged (it measures the neighbours then).
    const text = `page load ${name}: ${perf[name].ready_ms_median} ms median to data on screen (target <= 300 ms)`;
    if (loadPerCore <= 1.0) check(perf[name].ready_ms_median <= 300, text);
    else console.log(`note ${text}: not judged, load average ${loadPerCore.toFixed(1)} per core`);
  }
  fs.writeFileSync(path.join(outDir, 'dashboard-perf.json'),
    JSON.stringify({ chromium: browser.version(), load_average_per_core: +loadPerCore.toFixed(2), ...perf }, null, 2) + '\n');
  console.log(JSON.stringify(perf));
  for (const name of PAGES) {
    await visit(p, name);
    const bad = await labelProblems(p);
    check(bad.length === 0, `operator: ${name}: every control labelled ${bad.join(' ')}`);
    if (name !== 'audit') await p.screenshot({ path: path.join(outDir, `dashboard-${name}.png`), fullPage: true });
  }
  await visit(p, 'overview');
  const overviewText = await p.textContent('#page');
  check(sats.items.every((s) => overviewText.includes(s.name)), `overview: shows the satellite ${sats.items.map((s) => s.name).join(', ')}`);
  check(overviewText.includes(`${nFlybys} flybys in ${nWindows} windows`), 'overview: the schedule\'s flyby and window counts');
  {
    const src = await apiGet('/v1/sources');
    const stale = src.sources.filter((s) => !s.last_success || s.consecutive_failures > 0).length;
    check(overviewText.includes(`Inputs (${src.sources.length} scheduled sources)`), `overview: the inputs card counts ${src.sources.length} sources as the API`);
    check((await p.locator('[data-testid=inputs] .stale').count()) >= stale, `overview: ${stale} stale sources marked`);
    const rep = await apiGet('/v1/reprocessing?limit=1');
    const missing = rep.last[0]?.result?.missing_inputs ?? [];
    check((await p.locator('[data-testid=missing-inputs] li').count()) === missing.length,
      `overview: the latest nightly run's ${missing.length} missing inputs listed`);
  }
  await visit(p, 'track');
  check((await p.locator('[data-testid=arcs] path[data-flyby]').count()) === nFlybys, `track: ${nFlybys} flyby arcs`);
  check((await p.locator('[data-testid=windows] path[data-window]').count()) === nWindows, `track: ${nWindows} receiver-on windows`);
  check((await p.textContent('[data-testid=track-counts]')).includes(`${nFlybys} flybys, ${nWindows} receiver-on windows`), 'track: counts in the text');
  const emptyArcs = await p.locator('[data-testid=arcs] path[d=""]').count();
  check(emptyArcs === 0, `track: every flyby arc drawn (${emptyArcs} empty)`);
  const t0 = await p.textContent('#track-time');
  await p.focus('#track-slider');
  for (let i = 0; i < 10; ++i) await p.keyboard.press('ArrowRight');
  const t1 = await p.textContent('#track-time');
  check(t0 !== t1 && /^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ/.test(t1), `track: the time slider moves by keyboard (${t0.slice(0, 20)} -> ${t1.slice(0, 20)})`);
  await visit(p, 'schedule');
  check((await p.locator('svg.gantt rect.fly').count()) === nFlybys, `schedule: Gantt shows ${nFlybys} flybys`);
  check((await p.locator('svg.gantt g[data-window]').count()) === nWindows, `schedule: Gantt shows ${nWindows} windows`);
  check((await p.locator('[data-testid=windows-table] tbody tr').count()) === nWindows, 'schedule: window table rows');
  const schedText = await p.textContent('#page');
  const firstOn = new Date(sched.windows[0].gps_on).toISOString().replace(/\.\d{3}Z$/, 'Z');
  check(schedText.includes(firstOn), `schedule: times in ISO 8601 UTC (${firstOn}) with the browser in America/New_York`);
  await visit(p, 'od');
  check((await p.locator('[data-testid=od-error-plot] canvas').count()) === 1, 'od: error-vs-truth plot drawn');
  const tickGap = Number(await p.getAttribute('[data-testid=od-error-plot]', 'data-min-tick-gap-px'));
  check(tickGap >= 4, `od: time-axis labels do not overlap (smallest gap ${tickGap} px, measured in the canvas font)`);
  // Keyboard: from the top of the page, Tab reaches the navigation and Enter follows a link.
  await p.evaluate(() => { document.activeElement?.blur(); window.scrollTo(0, 0); });
  let reached = false;
  for (let i = 0; i < 12 && !reached; ++i) {
    await p.keyboard.press('Tab');
    reached = await p.evaluate(() => document.activeElement?.dataset?.page === 'schedule');
  }
  if (reached) await p.keyboard.press('Enter');
  await p.waitForSelector('#page[data-page="schedule"][data-ready="1"]').catch(() => {});
  check(reached && (await p.getAttribute('#page', 'data-page')) === 'schedule', 'keyboard: Tab reaches the navigation, Enter opens a page');
  check(!(await p.locator('a[data-page=audit]').isVisible()), 'operator: no audit-log link');
  // Approve in the page.
  await p.getByRole('button', { name: 'Approve schedule' }).click();
  await p.waitForSelector('[data-testid=schedule-status] [data-status=approved]', { timeout: 10000 });
  const after = await apiGet(`/v1/schedules/${schedId}`);
  check(after.status === 'approved', `operator: approved in the page; the API says '${after.status}' (by ${after.approved_by})`);
  check((await p.locator('#uploaded').isVisible()), 'operator: the approved schedule offers "Mark uploaded"');
  // A second plan over the same horizon with a shorter buffer: its diff against the approved one.
  const targets = (await apiGet('/v1/targets')).items.map((t) => t.name);
  const plan2 = await apiPost('/v1/schedules', { satellite: sched.satellite_id, targets, horizon: sched.horizon, buffer_s: 20, source: 'sgp4' });
  const s2 = await plan2.json();
  check(plan2.status === 201, `API: a second draft, schedule #${s2.id} (buffer 20 s)`);
  const d2 = await apiGet(`/v1/schedules/${s2.id}/diff`);
  await p.evaluate((id) => { location.hash = `#/schedule?id=${id}`; }, s2.id);
  await p.waitForFunction((id) => document.querySelector('#page[data-ready="1"] [data-testid=schedule-counts]') &&
    document.getElementById('schedule-pick')?.value === String(id), s2.id);
  const diffText = await p.textContent('[data-testid=diff]');
  const expectDiff = `Against schedule #${schedId}: ${d2.windows.added.length} added, ${d2.windows.removed.length} removed, ${d2.windows.moved.length} moved`;
  check(diffText.includes(expectDiff), `schedule: the diff as the API gives it (${expectDiff})`);
  await p.screenshot({ path: path.join(outDir, 'dashboard-schedule-diff.png'), fullPage: true });
  // Live progress: an SPS run queued through the API shows up on the jobs page and finishes there.
  const odWindow = (await apiGet('/v1/od-runs')).items.find((r) => r.method === 'rdekf').window;
  const spsStart = Date.parse(odWindow.start) + 3600e3;
  const queued = await apiPost('/v1/od-runs', { satellite: sched.satellite_id, method: 'sps',
    window: { start: new Date(spsStart).toISOString(), end: new Date(spsStart + 1800e3).toISOString() } });
  const jobId = (await queued.json()).job?.id;
  check(queued.status === 202 && jobId, `API: an SPS run queued as job #${jobId}`);
  await visit(p, 'jobs');
  const finished = await p.waitForFunction((id) => {
    const row = [...document.querySelectorAll('[data-testid=jobs] tbody tr')].find((tr) => tr.cells[0].textContent === String(id));
    return row && row.querySelector('[data-status=succeeded]');
  }, jobId, { timeout: 60000 }).then(() => true, () => false);
  check(finished, `jobs: job #${jobId} (SPS over 30 min) appears and reaches 'succeeded' without a reload`);
  // Stale inputs: a nightly reprocessing of a day the demo holds no navigation or EOP for
  // reports what it lacked, and the overview lists exactly that.
  const rq = await apiPost('/v1/reprocessing/run', { window: { start: '2025-06-01T00:00:00Z', end: '2025-06-02T00:00:00Z' } });
  const repJob = (await rq.json()).job?.id;
  let repDone = null;
  for (let i = 0; i < 300 && repJob; ++i) {
    const j = await apiGet(`/v1/jobs/${repJob}`);
    if (['succeeded', 'failed', 'cancelled'].includes(j.status)) { repDone = j; break; }
    await new Promise((r) => setTimeout(r, 200));
  }
  const lacked = repDone?.result?.missing_inputs ?? [];
  check(rq.status === 202 && lacked.length > 0, `API: reprocessing job #${repJob} of a day without inputs reports ${lacked.length} missing (${repDone?.status})`);
  await visit(p, 'overview');
  check((await p.locator('[data-testid=missing-inputs] li').count()) === lacked.length,
    `overview: the nightly run's ${lacked.length} missing inputs listed as stale`);
  await p.screenshot({ path: path.join(outDir, 'dashboard-overview-stale.png'), fullPage: true });
  check(op.errors.length === 0, `operator: no console errors ${op.errors.join(' | ')}`);

  // Admin: the audit log with the approval.
  const admin = await openAs('admin');
  check(await admin.page.locator('a[data-page=audit]').isVisible(), 'admin: audit-log link');
  await visit(admin.page, 'audit');
  const auditText = await admin.page.textContent('[data-testid=audit]');
  check(auditText.includes(`POST /v1/schedules/{id}/approve`), 'admin: the audit log lists the approval');
  await admin.page.screenshot({ path: path.join(outDir, 'dashboard-audit.png'), fullPage: true });
  check(admin.errors.length === 0, `admin: no console errors ${admin.errors.join(' | ')}`);

  for (const c of contexts) await c.close();
} catch (e) {
  failures.push(String(e && e.stack ? e.stack : e));
  console.error(e);
} finally {
  if (browser) await browser.close();
  stop();
}
console.log(failures.length ? `${failures.length} check(s) failed` : 'all dashboard checks passed');
process.exit(failures.length ? 1 : 0);
