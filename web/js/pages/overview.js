// Overview: satellites, the latest OD run and its accuracy, the next flybys
// of the newest schedule, schedule states, jobs, and the inputs: scheduled
// sources that never succeeded or fail now (GET /v1/sources) and what the
// latest nightly reprocessing lacked (its result's missing_inputs).
import { api } from '../api.js';
import { dur, h, iso, num, status, table } from '../format.js';
import { isOrbitRun, latestSchedule, scheduleFlybys } from './common.js';

export const title = 'Overview';

export async function render(root) {
  // Two chains (list -> detail) run side by side with the plain lists.
  const latestRun = async () => {
    const runs = (await api('/v1/od-runs?limit=1000')).items.filter(isOrbitRun).sort((a, b) => b.id - a.id);
    return runs.length ? api(`/v1/od-runs/${runs[0].id}`) : null;  // the list leaves metrics out
  };
  const [sats, latest, schedules, jobs, sched, sources, reprocessing] = await Promise.all([
    api('/v1/satellites?limit=1000'), latestRun(), api('/v1/schedules?limit=1000'),
    api('/v1/jobs?limit=1000'), latestSchedule(), api('/v1/sources'), api('/v1/reprocessing?limit=1')]);
  const byStatus = {};
  for (const s of schedules.items) byStatus[s.status] = (byStatus[s.status] || 0) + 1;
  const jobsBy = {};
  for (const j of jobs.items) jobsBy[j.status] = (jobsBy[j.status] || 0) + 1;

  const satCard = h('div', { class: 'card' }, h('h3', {}, `Satellites (${sats.items.length})`),
    table(null, [
      { label: 'Name', value: (s) => s.name }, { label: 'NORAD', value: (s) => s.norad_id ?? '—', num: true },
      { label: 'Antenna', value: (s) => s.receiver?.antenna ?? '—' }, { label: 'TTFF', value: (s) => dur(s.receiver?.ttff_s) },
    ], sats.items, { 'data-testid': 'satellites' }));

  let odCard;
  if (latest) {
    const m = latest.metrics || {};
    odCard = h('div', { class: 'card' }, h('h3', {}, 'Latest OD run'),
      h('dl', { class: 'kv' },
        h('dt', {}, 'Run'), h('dd', {}, h('a', { href: `#/od?id=${latest.id}` }, `#${latest.id} ${latest.method}`), ' ', status(latest.status)),
        h('dt', {}, 'Window'), h('dd', {}, `${iso(latest.window?.start)} – ${iso(latest.window?.end)}`),
        h('dt', {}, 'Position RMSE vs truth'), h('dd', { 'data-testid': 'od-rmse' }, m.truth_pos_rmse_m !== undefined ? `${num(m.truth_pos_rmse_m)} m` : 'no truth'),
        h('dt', {}, '95th percentile / max'), h('dd', {}, m.truth_pos_p95_m !== undefined ? `${num(m.truth_pos_p95_m)} m / ${num(m.truth_pos_max_m)} m` : '—'),
        h('dt', {}, 'Finished'), h('dd', {}, iso(latest.finished_at))));
  } else {
    odCard = h('div', { class: 'card' }, h('h3', {}, 'Latest OD run'), h('p', { class: 'muted' }, 'No OD run yet.'));
  }

  const flybys = sched ? scheduleFlybys(sched) : [];
  const flyCard = h('div', { class: 'card wide' },
    h('h3', {}, sched ? `Next flybys (schedule #${sched.id}, ${flybys.length} flybys in ${sched.windows.length} windows)` : 'Next flybys'),
    sched ? table(null, [
      { label: 'Target', value: (f) => f.target }, { label: 'Rise (UTC)', value: (f) => iso(f.rise) },
      { label: 'Set (UTC)', value: (f) => iso(f.set) }, { label: 'Max el.', value: (f) => `${num(f.max_elevation_deg, 1)}°`, num: true },
    ], flybys.slice(0, 8), { 'data-testid': 'next-flybys' }) : h('p', { class: 'muted' }, 'No schedule yet.'),
    sched ? h('p', {}, h('a', { href: `#/schedule?id=${sched.id}` }, 'All flybys and the schedule Gantt')) : null);

  const schedCard = h('div', { class: 'card' }, h('h3', {}, `Schedules (${schedules.items.length})`),
    h('ul', { 'data-testid': 'schedule-states' }, Object.entries(byStatus).map(([k, v]) => h('li', {}, status(k), ` ${v}`))),
    schedules.items.length ? null : h('p', { class: 'muted' }, 'None.'));
  const jobCard = h('div', { class: 'card' }, h('h3', {}, `Jobs (${jobs.items.length})`),
    jobs.items.length ? h('ul', {}, Object.entries(jobsBy).map(([k, v]) => h('li', {}, status(k), ` ${v}`))) : h('p', { class: 'muted' }, 'No jobs.'),
    h('p', {}, h('a', { href: '#/jobs' }, 'Jobs with live progress')));

  // A source is stale when it never succeeded or its latest fetches failed.
  const staleness = (s) => (!s.last_success ? 'never fetched'
    : s.consecutive_failures > 0 ? `failing (${s.consecutive_failures}): ${s.last_error?.error ?? ''}` : null);
  const nightly = reprocessing.last[0];
  const missing = nightly?.result?.missing_inputs ?? [];
  const inputsCard = h('div', { class: 'card wide', 'data-testid': 'inputs' }, h('h3', {}, `Inputs (${sources.sources.length} scheduled sources)`),
    sources.sources.length ? table(null, [
      { label: 'Source', value: (s) => s.id }, { label: 'Last success (UTC)', value: (s) => iso(s.last_success?.finished_at) },
      { label: 'Next run (UTC)', value: (s) => iso(s.next_run) },
      { label: 'State', value: (s) => { const st = staleness(s); return st ? h('strong', { class: 'stale' }, `stale: ${st}`) : 'ok'; } },
    ], sources.sources, { 'data-testid': 'sources' })
      : h('p', { class: 'muted' }, 'No scheduled sources configured (the sources section of the daemon\'s configuration): inputs arrive only by upload or a watched inbox.'),
    !nightly ? h('p', { class: 'muted' }, 'No nightly reprocessing yet.')
      : missing.length ? h('div', {}, h('p', {}, `Nightly reprocessing job #${nightly.id} lacked:`),
        h('ul', { 'data-testid': 'missing-inputs' }, missing.map((m) => h('li', { class: 'stale' }, `${m.input}: ${m.detail}`))))
        : h('p', {}, `Nightly reprocessing job #${nightly.id} had every input.`));

  root.append(h('div', { class: 'grid' }, satCard, odCard, flyCard, schedCard, jobCard, inputsCard));
}
