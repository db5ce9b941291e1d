// OD run page: the run's configuration, inputs and metrics; its position
// error against the truth over time (GET /v1/od-runs/{id}/errors) with the
// filter's 1-sigma beside it; the position covariance (sigma) and the
// satellites used per state (GET /v1/od-runs/{id}/states).
import { api } from '../api.js';
import { h, libraries, iso, num, seconds, status, table, timePlot } from '../format.js';
import { isOrbitRun, routeParam } from './common.js';

export const title = 'OD runs';

export async function render(root) {
  await libraries('uPlot');
  const runs = (await api('/v1/od-runs?limit=1000')).items.filter(isOrbitRun).sort((a, b) => b.id - a.id);
  if (!runs.length) { root.append(h('p', { class: 'muted' }, 'No OD runs yet (POST /v1/od-runs starts one).')); return; }
  const id = Number(routeParam('id')) || runs[0].id;
  const [run, errs, states] = await Promise.all([api(`/v1/od-runs/${id}`), api(`/v1/od-runs/${id}/errors?max_points=2000`),
    api(`/v1/od-runs/${id}/states`)]);
  const pick = h('select', { id: 'od-pick', onchange: (e) => { location.hash = `#/od?id=${e.target.value}`; } },
    runs.map((r) => h('option', { value: r.id, selected: r.id === id }, `#${r.id} ${r.method} ${r.status} ${iso(r.window?.start)}`)));
  const m = run.metrics || {};
  root.append(
    h('div', { class: 'toolbar' }, h('label', { for: 'od-pick' }, 'OD run'), pick),
    h('div', { class: 'grid' },
      h('div', { class: 'card' }, h('h3', {}, `Run #${run.id}`), h('dl', { class: 'kv' },
        h('dt', {}, 'Method'), h('dd', {}, run.method, ' ', status(run.status)),
        h('dt', {}, 'Window'), h('dd', {}, `${iso(run.window?.start)} – ${iso(run.window?.end)}`),
        h('dt', {}, 'States'), h('dd', { 'data-testid': 'od-states' }, String(run.state_count ?? states.count)),
        h('dt', {}, 'Message'), h('dd', {}, run.message ?? '—'),
        h('dt', {}, 'Software'), h('dd', {}, run.software_version))),
      h('div', { class: 'card' }, h('h3', {}, 'Inputs (provenance)'),
        table(null, [{ label: 'Role', value: (i) => i.role }, { label: 'File', value: (i) => i.original_name },
          { label: 'SHA-256', value: (i) => h('code', {}, i.sha256.slice(0, 12) + '…') }], run.inputs || [])),
      h('div', { class: 'card' }, h('h3', {}, 'Metrics'),
        table(null, [{ label: 'Name', value: (kv) => kv[0] }, { label: 'Value', value: (kv) => num(kv[1], 3), num: true }],
          Object.entries(m), { 'data-testid': 'od-metrics' }))));

  const width = Math.min(1200, Math.max(600, root.clientWidth || 1100));
  root.append(h('h3', {}, 'Position error against the truth'));
  if (errs.truth) {
    const el = h('div', { class: 'plot', 'data-testid': 'od-error-plot' });
    root.append(h('p', {}, `RMSE ${num(errs.position_rmse_m)} m, 95th percentile ${num(errs.position_p95_m)} m, max ${num(errs.position_max_m)} m over ${errs.evaluated} states (every ${errs.every}th plotted).`), el);
    timePlot(el, { title: '3D position error and the filter\'s 1-sigma', yLabel: 'm', width, data: [
      errs.items.map((e) => seconds(e.t)), errs.items.map((e) => e.position_error_m), errs.items.map((e) => e.sigma_position_m)],
      series: [{ label: '|r − r_truth| [m]', stroke: '#c0392b', width: 1 }, { label: '1σ position [m]', stroke: '#0b5cad', width: 1 }] });
  } else {
    root.append(h('p', { class: 'muted', 'data-testid': 'od-error-plot' }, errs.note || 'No truth.'));
  }

  root.append(h('h3', {}, 'Covariance and satellites used'));
  const every = Math.max(1, Math.ceil(states.items.length / 3000));
  const st = states.items.filter((_, i) => i % every === 0);
  const cov = h('div', { class: 'plot', 'data-testid': 'od-sigma-plot' });
  root.append(cov);
  timePlot(cov, { title: 'Position 1σ from the covariance', yLabel: 'm', width, data: [st.map((s) => seconds(s.t)), st.map((s) => s.sigma_position_m)],
    series: [{ label: '1σ position [m]', stroke: '#0b5cad', width: 1 }] });
  if (st.some((s) => s.satellites_used !== null)) {
    const used = h('div', { class: 'plot', 'data-testid': 'od-sats-plot' });
    root.append(used);
    timePlot(used, { title: 'GPS satellites used', yLabel: 'count', width, data: [st.map((s) => seconds(s.t)), st.map((s) => s.satellites_used)],
      series: [{ label: 'satellites', stroke: '#1a7f37', width: 1 }] });
  } else {
    root.append(h('p', { class: 'muted', 'data-testid': 'od-sats-plot' }, `Satellites used: not recorded per state by the ${run.method} method (SPS runs record them).`));
  }
  root.append(h('h3', {}, 'Residuals'),
    h('p', { class: 'note' }, 'Pseudorange residuals are not stored per epoch by OD runs, so the API cannot serve them yet (not implemented); the run\'s counts of pseudoranges used and epochs rejected are in the metrics above.'));
}
