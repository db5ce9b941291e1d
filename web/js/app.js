// The dashboard shell: token sign-in (GET /v1/whoami tells the role), hash
// routes (#/overview, #/track, ...), one module per page. What the role may
// not do is not shown (data-min-role); the API refuses it all the same.
import { api, cacheMe, cachedMe, setToken, token } from './api.js';
import { h } from './format.js';
import * as overview from './pages/overview.js';
import * as track from './pages/track.js';
import * as schedule from './pages/schedule.js';
import * as od from './pages/od.js';
import * as jobs from './pages/jobs.js';
import * as attitude from './pages/attitude.js';
import * as audit from './pages/audit.js';

const PAGES = { overview, track, schedule, od, jobs, attitude, audit };
const RANK = { viewer: 1, operator: 2, admin: 3 };
const ctx = { me: null, can: (role) => !!ctx.me && RANK[ctx.me.role] >= RANK[role] };
let current = null;  // the page's cleanup (timers)

function applyRole(root = document) {
  for (const el of root.querySelectorAll('[data-min-role]')) el.hidden = !ctx.can(el.dataset.minRole);
}

async function signIn(secret) {
  setToken(secret);
  try {
    ctx.me = await api('/v1/whoami');
    cacheMe(ctx.me);
  } catch (e) {
    setToken('');
    ctx.me = null;
    throw e;
  }
}

function showSignIn(message = '') {
  document.getElementById('nav').hidden = true;
  document.getElementById('who').replaceChildren();
  document.getElementById('page').replaceChildren();
  const form = document.getElementById('signin');
  form.hidden = false;
  document.getElementById('signin-error').textContent = message;
  document.getElementById('token').focus();
}

function showWho() {
  const out = h('button', { type: 'button', class: 'secondary', onclick: () => { setToken(''); ctx.me = null; showSignIn(); } }, 'Sign out');
  document.getElementById('who').replaceChildren(
    h('span', { 'data-testid': 'who' }, `Signed in as ${ctx.me.name} (${ctx.me.role}) `), out);
}

async function route() {
  if (!ctx.me) return showSignIn();
  const name = (location.hash.replace(/^#\/?/, '').split('?')[0]) || 'overview';
  const page = PAGES[name] || overview;
  const pageName = PAGES[name] ? name : 'overview';
  for (const a of document.querySelectorAll('nav a')) {
    if (a.dataset.page === pageName) a.setAttribute('aria-current', 'page'); else a.removeAttribute('aria-current');
  }
  if (current) current();
  current = null;
  const root = document.getElementById('page');
  root.replaceChildren(h('p', { class: 'muted' }, 'Loading…'));
  root.dataset.page = pageName;
  delete root.dataset.ready;
  document.title = `ogns · ${page.title}`;
  try {
    const el = h('section', { 'aria-labelledby': 'page-title' }, h('h2', { id: 'page-title' }, page.title));
    current = (await page.render(el, ctx)) || null;
    root.replaceChildren(el);
    applyRole(root);
  } catch (e) {
    if (e.status === 401) return showSignIn(`Signed out: ${e.message}`);
    root.replaceChildren(h('h2', { id: 'page-title' }, page.title), h('p', { class: 'error', role: 'alert' }, e.message));
  }
  root.dataset.ready = '1';
  // For the end-to-end test's page-load figure: data on screen, ms after navigation start.
  performance.mark(`ogns-ready:${pageName}`);
}

async function start() {
  document.getElementById('signin').addEventListener('submit', async (ev) => {
    ev.preventDefault();
    try {
      await signIn(document.getElementById('token').value.trim());
      document.getElementById('token').value = '';
      document.getElementById('signin').hidden = true;
      document.getElementById('nav').hidden = false;
      applyRole();
      showWho();
      await route();
      document.getElementById('main').focus();
    } catch (e) {
      document.getElementById('signin-error').textContent = `Sign-in refused: ${e.message}`;
    }
  });
  window.addEventListener('hashchange', route);
  if (token()) {
    const signedIn = () => { document.getElementById('nav').hidden = false; applyRole(); showWho(); };
    const cached = cachedMe();
    if (cached) {
      // A reload: draw at once with the role whoami gave at sign-in, and check the token meanwhile
      // (the API decides what the token may do either way; a revoked token returns to the form).
      ctx.me = cached;
      signedIn();
      signIn(token()).then(() => { signedIn(); applyRole(document.getElementById('page')); }, () => showSignIn('Signed out: the token was refused'));
    } else {
      try { await signIn(token()); signedIn(); } catch { /* fall through to the form */ }
    }
  }
  await route();
}

start();
