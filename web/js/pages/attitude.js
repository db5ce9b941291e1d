// Attitude runs (GET /v1/attitude-runs): method, window, accuracy against a
// truth; the selected run's error and 1-sigma over time.
import { api } from '../api.js';
import { h, libraries, iso, num, seconds, table, timePlot } from '../format.js';
import { routeParam } from './common.js';

export const title = 'Attitude runs';

export async function render(root) {
  await libraries('uPlot');
  const runs = (await api('/v1/attitude-runs?limit=1000')).items.sort((a, b) => b.id - a.id);
  if (!runs.length) {
    root.append(h('p', { class: 'muted', 'data-testid': 'attitude-runs' }, 'No attitude runs yet (POST /v1/attitude-runs with magnetometer, Sun sensor and gyro telemetry starts one).'));
    return;
  }
  root.append(table(null, [
    { label: '#', value: (r) => h('a', { href: `#/attitude?id=${r.id}` }, `#${r.id}`) }, { label: 'Method', value: (r) => r.method },
    { label: 'Window (UTC)', value: (r) => `${iso(r.window.start)} – ${iso(r.window.end)}` },
    { label: 'Samples (valid)', value: (r) => `${r.samples} (${r.valid_samples})`, num: true },
    { label: 'Error RMSE / max', value: (r) => (r.accuracy ? `${num(r.accuracy.rmse_deg, 2)}° / ${num(r.accuracy.max_deg, 2)}°` : 'no truth'), num: true },
    { label: 'Orbit', value: (r) => r.orbit.source },
  ], runs, { 'data-testid': 'attitude-runs' }));
  const id = Number(routeParam('id')) || runs[0].id;
  const st = await api(`/v1/attitude-runs/${id}/states`);
  const every = Math.max(1, Math.ceil(st.items.length / 3000));
  const rows = st.items.filter((_, i) => i % every === 0);
  const el = h('div', { class: 'plot' });
  root.append(h('h3', {}, `Run #${id}: attitude error and 1σ`), el);
  const sig = (s) => (s.sigma_rad ? (Math.hypot(...s.sigma_rad) * 180) / Math.PI : null);
  timePlot(el, { title: 'Attitude error against the truth and the filter 1σ', yLabel: 'deg', width: 1100,
    data: [rows.map((s) => seconds(s.t)), rows.map((s) => s.error_deg), rows.map(sig)],
    series: [{ label: 'error [deg]', stroke: '#c0392b', width: 1 }, { label: '1σ [deg]', stroke: '#0b5cad', width: 1 }] });
}
