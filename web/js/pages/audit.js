// Audit log of mutating calls (GET /v1/audit, admin only: the link is shown
// to admins and the API refuses everyone else).
import { api } from '../api.js';
import { h, iso, table } from '../format.js';

export const title = 'Audit log';

export async function render(root, ctx) {
  if (!ctx.can('admin')) { root.append(h('p', { class: 'muted' }, 'The audit log is for admins.')); return; }
  const items = (await api('/v1/audit?limit=1000')).items.sort((a, b) => b.id - a.id);
  root.append(table(`${items.length} entries, newest first`, [
    { label: 'At (UTC)', value: (a) => iso(a.at) }, { label: 'Actor', value: (a) => a.actor }, { label: 'Action', value: (a) => a.action },
    { label: 'Object', value: (a) => a.object ?? '' }, { label: 'Status', value: (a) => a.status, num: true },
  ], items, { 'data-testid': 'audit' }));
}
