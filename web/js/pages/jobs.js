// Jobs with live progress: the list refreshes every 2 s while a job is
// queued or running (GET /v1/jobs); operators may cancel.
import { api } from '../api.js';
import { h, iso, status, table } from '../format.js';

export const title = 'Jobs';

export async function render(root, ctx) {
  const holder = h('div', { 'aria-live': 'polite', 'data-testid': 'jobs' });
  const message = h('p', { role: 'status' });
  root.append(message, holder);
  let timer = null;
  const cancel = async (id) => {
    try { await api(`/v1/jobs/${id}/cancel`, { method: 'POST' }); message.textContent = `Job #${id}: cancel requested.`; } catch (e) { message.textContent = `Refused: ${e.message}`; }
    refresh();
  };
  const refresh = async () => {
    const jobs = (await api('/v1/jobs?limit=200')).items.sort((a, b) => b.id - a.id);
    holder.replaceChildren(jobs.length ? table(null, [
      { label: '#', value: (j) => j.id, num: true }, { label: 'Kind', value: (j) => j.kind }, { label: 'Status', value: (j) => status(j.status) },
      { label: 'Progress', value: (j) => h('span', {}, h('progress', { class: 'progress', max: 1, value: j.progress ?? 0, 'aria-label': `job ${j.id} progress` }), ` ${Math.round(100 * (j.progress ?? 0))} %`) },
      { label: 'Message', value: (j) => j.message ?? '' }, { label: 'Created (UTC)', value: (j) => `${iso(j.created_at)} by ${j.created_by}` },
      { label: 'Finished (UTC)', value: (j) => iso(j.finished_at) },
      { label: 'Action', value: (j) => (['queued', 'running'].includes(j.status)
        ? h('button', { type: 'button', class: 'secondary', 'data-min-role': 'operator', onclick: () => cancel(j.id) }, `Cancel job ${j.id}`) : '') },
    ], jobs) : h('p', { class: 'muted' }, 'No jobs (OD runs, attitude runs and reprocessing run as jobs).'));
    for (const el of holder.querySelectorAll('[data-min-role]')) el.hidden = !ctx.can(el.dataset.minRole);
    const live = jobs.some((j) => ['queued', 'running'].includes(j.status));
    timer = live ? setTimeout(refresh, 2000) : null;
  };
  await refresh();
  return () => { if (timer) clearTimeout(timer); };
}
