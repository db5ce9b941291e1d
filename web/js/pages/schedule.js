// Flyby timeline and schedule Gantt: the receiver-on windows against the
// flybys that justify them (one row per target), TTFF and buffers visible;
// approve / uploaded buttons for operators; the diff against the
// satellite's last approved schedule.
import { api, token } from '../api.js';
import { dur, h, iso, num, seconds, status, svg, table } from '../format.js';
import { routeParam, scheduleFlybys } from './common.js';

export const title = 'Flybys & schedule';

// The Gantt over [t0, t1] (s; default the horizon); bars outside are left out.
function gantt(s, t0 = seconds(s.horizon.start), t1 = seconds(s.horizon.end)) {
  const all = scheduleFlybys(s);
  const targets = [...new Set(all.map((f) => f.target))].sort();
  const inside = (a, b) => seconds(b) >= t0 && seconds(a) <= t1;
  const flybys = all.filter((f) => inside(f.rise, f.set));
  const L = 110, R = 10, W = 1200, row = 22, top = 24;
  const H = top + row * (targets.length + 1) + 8;
  const x = (t) => L + ((Math.min(t1, Math.max(t0, seconds(t))) - t0) / (t1 - t0)) * (W - L - R);
  const tick = (t1 - t0) > 12 * 3600 ? 10800 : (t1 - t0) > 4 * 3600 ? 3600 : 1800;
  const el = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'gantt', role: 'img',
    'aria-label': `Gantt of schedule ${s.id}: ${s.windows.length} receiver-on windows and ${flybys.length} flybys over ${targets.length} targets` });
  const axis = svg('g', { class: 'axis' });
  for (let t = Math.ceil(t0 / tick) * tick; t <= t1; t += tick) {
    const xx = L + ((t - t0) / (t1 - t0)) * (W - L - R);
    axis.append(svg('line', { x1: xx, x2: xx, y1: top - 4, y2: H }));
    axis.append(svg('text', { x: xx + 2, y: 12 }, iso(t).slice(5, 16) + 'Z'));
  }
  el.append(axis);
  el.append(svg('text', { x: 4, y: top + 15 }, 'receiver'));
  s.windows.forEach((w, i) => {
    if (!inside(w.gps_on, w.gps_off)) return;
    const a = x(w.gps_on), b = x(w.gps_off);
    const g = svg('g', { 'data-window': i });
    g.append(svg('rect', { class: 'win', x: a, y: top + 2, width: Math.max(1, b - a), height: row - 4 },
      svg('title', {}, `window ${i + 1}: on ${iso(w.gps_on)}, off ${iso(w.gps_off)} (${dur(w.on_s)}); TTFF ${dur(s.ttff_s)}, buffer ${dur(s.buffer_s)}`)));
    // Switch-on to the fine window: the TTFF the receiver needs before its first fix.
    g.append(svg('rect', { class: 'ttff', x: a, y: top + 2, width: Math.max(1, x(w.fine_start) - a), height: 5 }));
    el.append(g);
  });
  targets.forEach((name, k) => {
    const y = top + row * (k + 1);
    el.append(svg('text', { x: 4, y: y + 15 }, name));
    for (const f of flybys.filter((ff) => ff.target === name)) {
      const a = x(f.rise), b = x(f.set);
      el.append(svg('rect', { class: 'fly', x: a, y: y + 5, width: Math.max(2, b - a), height: row - 10, 'data-flyby': f.flyby_id },
        svg('title', {}, `${name}: rise ${iso(f.rise)}, set ${iso(f.set)}, max elevation ${num(f.max_elevation_deg, 1)}°, margin ${num(f.margin_s, 1)} s`)));
    }
  });
  return el;
}

function diffView(d) {
  if (!d.against) return h('p', { 'data-testid': 'diff' }, 'No approved schedule of this satellite to compare with: every window is new ',
    `(${d.windows.added.length} added).`);
  const w = d.windows;
  const rows = [...(w.added || []).map((x) => ({ kind: 'added', ...x })), ...(w.removed || []).map((x) => ({ kind: 'removed', ...x })),
    ...(w.moved || []).map((x) => ({ kind: 'moved', ...x }))];
  return h('div', { 'data-testid': 'diff' },
    h('p', {}, `Against schedule #${d.against}: ${(w.added || []).length} added, ${(w.removed || []).length} removed, ${(w.moved || []).length} moved; on-time ${dur(d.on_seconds.against)} → ${dur(d.on_seconds.this)}.`),
    rows.length ? table(null, [{ label: 'Change', value: (r) => r.kind },
      { label: 'On (UTC)', value: (r) => r.kind === 'moved' ? `${iso(r.from.gps_on)} → ${iso(r.to.gps_on)}` : iso(r.gps_on) }, { label: 'Off (UTC)', value: (r) => r.kind === 'moved' ? `${iso(r.from.gps_off)} → ${iso(r.to.gps_off)}` : iso(r.gps_off) }], rows) : null);
}

// The time-tagged command list as a file (the API wants the bearer token, so not a plain link).
async function download(id) {
  const res = await fetch(`/v1/schedules/${id}/commands?format=csv`, { headers: { Authorization: `Bearer ${token()}` } });
  const a = h('a', { href: URL.createObjectURL(await res.blob()), download: `ogns-schedule-${id}-commands.csv` });
  document.body.append(a);
  a.click();
  a.remove();
}

export async function render(root, ctx) {
  const list = (await api('/v1/schedules?limit=1000')).items.sort((a, b) => b.id - a.id);
  if (!list.length) { root.append(h('p', { class: 'muted' }, 'No schedules yet (POST /v1/schedules plans one).')); return; }
  const id = Number(routeParam('id')) || list[0].id;
  const [s, d] = await Promise.all([api(`/v1/schedules/${id}`), api(`/v1/schedules/${id}/diff`)]);
  const flybys = scheduleFlybys(s);

  const pick = h('select', { id: 'schedule-pick', onchange: (e) => { location.hash = `#/schedule?id=${e.target.value}`; } },
    list.map((x) => h('option', { value: x.id, selected: x.id === id }, `#${x.id} ${x.status} ${iso(x.horizon.start)}`)));
  const message = h('p', { role: 'status', 'aria-live': 'polite', id: 'schedule-message' });
  // Zoom: the whole horizon or one 3-hour slice of it.
  const h0 = seconds(s.horizon.start), h1 = seconds(s.horizon.end);
  const slices = [];
  for (let t = h0; t < h1; t += 10800) slices.push([t, Math.min(h1, t + 10800)]);
  const ganttHolder = h('div', {}, gantt(s));
  const zoomPick = h('select', { id: 'gantt-zoom', onchange: (e) => {
    const k = Number(e.target.value);
    ganttHolder.replaceChildren(k < 0 ? gantt(s) : gantt(s, ...slices[k]));
  } }, h('option', { value: -1 }, 'whole horizon'), slices.map(([a, b], k) => h('option', { value: k }, `${iso(a)} – ${iso(b)}`)));
  const zoom = h('div', { class: 'toolbar' }, h('label', { for: 'gantt-zoom' }, 'Gantt span'), zoomPick);
  const step = async (what) => {
    try {
      await api(`/v1/schedules/${id}/${what}`, { method: 'POST' });
      message.textContent = `Schedule #${id}: ${what === 'approve' ? 'approved' : 'marked uploaded'}.`;
      window.dispatchEvent(new HashChangeEvent('hashchange'));
    } catch (e) {
      message.textContent = `Refused: ${e.message}`;
    }
  };
  const actions = h('div', { class: 'toolbar', 'data-min-role': 'operator' },
    s.status === 'draft' ? h('button', { type: 'button', id: 'approve', onclick: () => step('approve') }, 'Approve schedule') : null,
    s.status === 'approved' ? h('button', { type: 'button', id: 'uploaded', onclick: () => step('uploaded') }, 'Mark uploaded') : null);

  root.append(
    h('div', { class: 'toolbar' }, h('label', { for: 'schedule-pick' }, 'Schedule'), pick,
      h('button', { type: 'button', class: 'secondary', onclick: () => download(id) }, 'Download commands (CSV)')),
    h('dl', { class: 'kv' },
      h('dt', {}, 'Status'), h('dd', { 'data-testid': 'schedule-status' }, status(s.status),
        s.approved_by ? ` by ${s.approved_by} at ${iso(s.approved_at)}` : '', s.uploaded_by ? `; uploaded by ${s.uploaded_by} at ${iso(s.uploaded_at)}` : ''),
      h('dt', {}, 'Horizon'), h('dd', {}, `${iso(s.horizon.start)} – ${iso(s.horizon.end)}`),
      h('dt', {}, 'Windows / flybys'), h('dd', { 'data-testid': 'schedule-counts' }, `${s.windows.length} receiver-on windows, ${flybys.length} flybys`),
      h('dt', {}, 'Duty cycle'), h('dd', {}, `${num(100 * s.duty_cycle, 1)} % (${dur(s.on_seconds)} on, ${num(s.energy_wh, 2)} Wh at ${num(s.receiver_power_w, 1)} W)`),
      h('dt', {}, 'TTFF / buffer'), h('dd', {}, `${dur(s.ttff_s)} / ${dur(s.buffer_s)}`),
      h('dt', {}, 'Ephemeris'), h('dd', {}, s.ephemeris_source)),
    actions, message,
    h('h3', {}, 'Gantt: receiver windows vs the flybys that justify them'),
    h('div', { class: 'legend' },
      h('span', {}, h('span', { class: 'swatch', style: 'background:#fde6c4;border:1px solid #f0a030' }), 'receiver on (gps_on – gps_off)'),
      h('span', {}, h('span', { class: 'swatch', style: 'background:#f0a030' }), 'TTFF after switch-on'),
      h('span', {}, h('span', { class: 'swatch', style: 'background:#c0392b' }), 'flyby (rise – set)')),
    zoom, ganttHolder,
    h('h3', {}, 'Diff'), diffView(d),
    h('h3', {}, 'Windows and their flybys'),
    h('div', { class: 'scroll' }, table(null, [
      { label: '#', value: (w) => w.i + 1, num: true },
      { label: 'GPS on (UTC)', value: (w) => iso(w.gps_on) }, { label: 'Fine window (UTC)', value: (w) => `${iso(w.fine_start)} – ${iso(w.fine_end)}` },
      { label: 'GPS off (UTC)', value: (w) => iso(w.gps_off) }, { label: 'On', value: (w) => dur(w.on_s), num: true },
      { label: 'Flybys (rise – set, max el., margin)', value: (w) => h('ul', {}, w.reasons.map((r) =>
        h('li', { 'data-flyby': r.flyby_id }, `${r.target} ${iso(r.rise)} – ${iso(r.set)}, ${num(r.max_elevation_deg, 1)}°, margin ${num(r.margin_s, 1)} s`))) },
    ], s.windows.map((w, i) => ({ ...w, i })), { 'data-testid': 'windows-table' })));
}
