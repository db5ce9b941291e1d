// Ground track on a world map (Natural Earth 110m coastlines from the
// world-atlas package, equirectangular projection by d3-geo): the track over
// a schedule's horizon (GET /v1/satellites/{id}/track, SGP4), the targets,
// the flyby arcs (rise..set) and the receiver-on windows (gps_on..gps_off)
// highlighted, and a time slider that moves the satellite.
import { api } from '../api.js';
import { h, libraries, iso, seconds, svg } from '../format.js';
import { latestSchedule, routeParam, scheduleFlybys } from './common.js';

export const title = 'Ground track';
const W = 1000, H = 500;
let world = null;  // the topojson, fetched once from this daemon

// Track points between t0 and t1 (ISO) as a GeoJSON LineString (d3-geo cuts it at the antimeridian).
function segment(points, t0, t1) {
  const a = seconds(t0), b = seconds(t1);
  const coords = points.filter((p) => p.s >= a && p.s <= b).map((p) => [p.lon, p.lat]);
  return coords.length >= 2 ? { type: 'LineString', coordinates: coords } : null;
}

export async function render(root) {
  await libraries('d3', 'topojson');
  const id = routeParam('id');
  const [sched, targets] = await Promise.all([id ? api(`/v1/schedules/${id}`) : latestSchedule(), api('/v1/targets?limit=1000')]);
  if (!sched) { root.append(h('p', { class: 'muted' }, 'No schedule yet: the track is drawn over a schedule\'s horizon.')); return; }
  if (!world) world = await (await fetch('vendor/countries-110m.json')).json();
  const tr = await api(`/v1/satellites/${sched.satellite_id}/track?start=${encodeURIComponent(sched.horizon.start)}&end=${encodeURIComponent(sched.horizon.end)}&step_s=30`);
  const points = tr.items.map((p) => ({ s: seconds(p.t), t: p.t, lat: p.lat_deg, lon: p.lon_deg, hgt: p.height_m }));
  const flybys = scheduleFlybys(sched);

  const projection = d3.geoEquirectangular().fitSize([W, H], { type: 'Sphere' });
  const path = d3.geoPath(projection);
  const map = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'map', role: 'img',
    'aria-label': `World map with the ground track of satellite ${sched.satellite_id} from ${iso(sched.horizon.start)} to ${iso(sched.horizon.end)}, ${targets.items.length} targets, ${flybys.length} flyby arcs and ${sched.windows.length} receiver-on windows` });
  map.append(svg('path', { class: 'graticule', d: path(d3.geoGraticule10()) }));
  map.append(svg('path', { class: 'land', d: path(topojson.feature(world, world.objects.countries)) }));
  map.append(svg('path', { class: 'track', d: path({ type: 'LineString', coordinates: points.map((p) => [p.lon, p.lat]) }) }));
  const onGroup = svg('g', { 'data-testid': 'windows' });
  for (const w of sched.windows) {
    const g = segment(points, w.gps_on, w.gps_off);
    onGroup.append(svg('path', { class: 'on', d: g ? path(g) : '', 'data-window': '1' },
      svg('title', {}, `receiver on ${iso(w.gps_on)} – ${iso(w.gps_off)}`)));
  }
  map.append(onGroup);
  const arcGroup = svg('g', { 'data-testid': 'arcs' });
  for (const f of flybys) {
    const g = segment(points, f.rise, f.set);
    arcGroup.append(svg('path', { class: 'arc', d: g ? path(g) : '', 'data-flyby': '1' },
      svg('title', {}, `${f.target}: ${iso(f.rise)} – ${iso(f.set)}`)));
  }
  map.append(arcGroup);
  for (const t of targets.items) {
    const [x, y] = projection([t.lon_deg, t.lat_deg]);
    map.append(svg('circle', { class: 'target', cx: x, cy: y, r: 4 }, svg('title', {}, t.name)));
    map.append(svg('text', { x: x + 6, y: y + 4 }, t.name));
  }
  const sat = svg('circle', { class: 'sat', r: 6 });
  map.append(sat);

  const readout = h('output', { id: 'track-time', for: 'track-slider', 'aria-live': 'polite' });
  const slider = h('input', { id: 'track-slider', type: 'range', min: 0, max: points.length - 1, step: 1, value: 0 });
  const place = () => {
    const p = points[Number(slider.value)];
    const [x, y] = projection([p.lon, p.lat]);
    sat.setAttribute('cx', x);
    sat.setAttribute('cy', y);
    const on = sched.windows.some((w) => p.s >= seconds(w.gps_on) && p.s <= seconds(w.gps_off));
    readout.textContent = `${iso(p.t)}  lat ${p.lat.toFixed(2)}°, lon ${p.lon.toFixed(2)}°, ${(p.hgt / 1000).toFixed(0)} km, receiver ${on ? 'on' : 'off'}`;
    slider.setAttribute('aria-valuetext', iso(p.t));
  };
  slider.addEventListener('input', place);
  place();

  root.append(
    h('p', {}, `Schedule `, h('a', { href: `#/schedule?id=${sched.id}` }, `#${sched.id}`), `, ${iso(sched.horizon.start)} – ${iso(sched.horizon.end)}; track ${tr.ephemeris}, every ${tr.step_s} s. `,
      h('span', { 'data-testid': 'track-counts' }, `${flybys.length} flybys, ${sched.windows.length} receiver-on windows, ${targets.items.length} targets`)),
    h('div', { class: 'toolbar' }, h('label', { for: 'track-slider' }, 'Time (UTC)'), slider, readout),
    map,
    h('div', { class: 'legend' },
      h('span', {}, h('span', { class: 'swatch', style: 'background:#57606a' }), 'ground track'),
      h('span', {}, h('span', { class: 'swatch', style: 'background:#f0a030' }), 'receiver on'),
      h('span', {}, h('span', { class: 'swatch', style: 'background:#c0392b' }), 'flyby arc (rise–set)'),
      h('span', {}, h('span', { class: 'swatch', style: 'background:#0b5cad' }), 'satellite at the slider time')));
}
