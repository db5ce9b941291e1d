// The vendored libraries as globals (d3, topojson, uPlot), loaded once, on
// the first page that draws a map or a plot (the overview and schedule
// pages need none, and load faster without them).
const LIBS = { d3: ['vendor/d3-array.min.js', 'vendor/d3-geo.min.js'], topojson: ['vendor/topojson-client.min.js'], uPlot: ['vendor/uPlot.iife.min.js'] };
const loading = {};
function script(src) {
  return loading[src] || (loading[src] = new Promise((resolve, reject) => {
    const el = document.createElement('script');
    el.src = src;
    el.async = false;  // in order: d3-geo needs d3-array
    el.onload = resolve;
    el.onerror = () => reject(new Error(`${src} missing: run npm ci in web/ and rebuild (see the README)`));
    document.head.append(el);
  }));
}
export async function libraries(...names) {
  await Promise.all(names.flatMap((n) => LIBS[n]).map(script));
}

// Shared formatting: every time is UTC in ISO 8601 (YYYY-MM-DDTHH:MM:SSZ).
export function iso(t) {
  if (t === null || t === undefined || t === '') return '—';
  const d = t instanceof Date ? t : new Date(typeof t === 'number' ? t * 1000 : t);
  if (Number.isNaN(d.getTime())) return String(t);
  return d.toISOString().replace(/\.\d{3}Z$/, 'Z');
}
export const seconds = (t) => new Date(t).getTime() / 1000;
export function dur(s) {
  if (s === null || s === undefined) return '—';
  const m = Math.floor(s / 60), r = Math.round(s - 60 * m);
  return m ? `${m} min ${r} s` : `${r} s`;
}
export const num = (x, digits = 2) => (x === null || x === undefined || Number.isNaN(x) ? '—' : Number(x).toFixed(digits));

// Element helper: h('td', {class: 'num'}, 'text', child...).
export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === false || v === null || v === undefined) continue;
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else if (k.startsWith('on')) el.addEventListener(k.slice(2), v);
    else el.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) {
    if (c === null || c === undefined || c === false) continue;
    el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return el;
}
export function svg(tag, attrs = {}, ...children) {
  const el = document.createElementNS('http://www.w3.org/2000/svg', tag);
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) el.setAttribute(k, v);
  for (const c of children.flat()) if (c) el.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return el;
}
export const status = (s) => h('span', { class: `status status-${s}`, 'data-status': s }, s);

// A table from column specs [{label, value: row => text|Node, num}].
export function table(caption, cols, rows, attrs = {}) {
  return h('table', attrs,
    caption ? h('caption', { class: 'muted' }, caption) : null,
    h('thead', {}, h('tr', {}, cols.map((c) => h('th', { scope: 'col', class: c.num ? 'num' : null }, c.label)))),
    h('tbody', {}, rows.map((r) => h('tr', {}, cols.map((c) => h('td', { class: c.num ? 'num' : null }, c.value(r)))))));
}

// uPlot with a UTC time axis (its default is the browser's zone).
// Tick labels are ISO 8601 UTC: "HH:MM" (or "HH:MM:SS" for spans under a few
// minutes) with the date "MM-DD" on a second line at the first tick and
// wherever the day changes, so a day-long span does not print the same date
// twelve times and labels never run into each other (X_TICK_SPACE_PX is the
// least distance uPlot keeps between ticks; a two-line label is ~45 px wide
// in the 12 px axis font).
const X_TICK_SPACE_PX = 70;
export function timeTickLabels(splits) {
  if (!splits.length) return [];
  const step = splits.length > 1 ? splits[1] - splits[0] : 60;
  const clock = (v) => iso(v).slice(11, step < 60 ? 19 : 16);
  return splits.map((v, i) => {
    const day = iso(v).slice(5, 10);
    const newDay = i === 0 || iso(splits[i - 1]).slice(5, 10) !== day;
    return newDay ? `${clock(v)}\n${day}` : clock(v);
  });
}
// After each draw, the smallest horizontal gap in CSS px between adjacent
// x tick labels as drawn (negative = overlap), on the plot element as
// data-min-tick-gap-px, so the browser test checks what a reader sees.
function recordTickGap(u, el) {
  const ax = u.axes[0];
  const splits = ax._splits || [], labels = ax._values || [];
  if (splits.length < 2) { el.dataset.minTickGapPx = 'Infinity'; return; }
  const ctx = u.ctx;
  ctx.save();
  ctx.font = ax.font?.[0] || '12px system-ui, -apple-system, sans-serif';
  const pxr = ax.font?.[1] && ax.font?.[2] ? ax.font[1] / ax.font[2] : (window.devicePixelRatio || 1);  // [font, device px, CSS px]
  const width = (s) => Math.max(...String(s).split('\n').map((line) => ctx.measureText(line).width)) / pxr;
  let gap = Infinity;
  for (let i = 1; i < splits.length; ++i) {
    const x0 = u.valToPos(splits[i - 1], 'x'), x1 = u.valToPos(splits[i], 'x');
    gap = Math.min(gap, (x1 - x0) - (width(labels[i - 1]) + width(labels[i])) / 2);
  }
  ctx.restore();
  el.dataset.minTickGapPx = gap.toFixed(1);
}
export function timePlot(el, { title, series, data, width = 900, height = 260, yLabel }) {
  const opts = {
    title, width, height,
    tzDate: (ts) => uPlot.tzDate(new Date(ts * 1000), 'Etc/UTC'),
    scales: { x: { time: true } },
    axes: [{ label: 'UTC', space: X_TICK_SPACE_PX, size: 56, values: (u, splits) => timeTickLabels(splits) }, { label: yLabel }],
    series: [{ label: 'UTC', value: (u, v) => (v === null ? '—' : iso(v)) }, ...series],
    hooks: { draw: [(u) => recordTickGap(u, el)] },
  };
  return new uPlot(opts, data, el);
}
