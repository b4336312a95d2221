// Who this browser is to the server (GET /api/session): the mode ("open": everyone may do
// everything; "token": only the teacher's token changes anything; "students": each student
// changes only their own runs) and the identity (a student by the name they typed once, kept
// by the server's HttpOnly cookie; the teacher by the token; or none). A server without
// /api/session is an open one.
import { request, token } from './api.js';

export const session = { mode: 'open', identity: null };

export async function loadSession() {
  try {
    const t = token();
    const res = await fetch('/api/session', { headers: { Accept: 'application/json', ...(t ? { Authorization: `Bearer ${t}` } : {}) } });
    if (res.ok) {
      const body = await res.json();
      session.mode = body.mode ?? 'open';
      session.identity = body.identity ?? null;
    }
  } catch { /* unreachable: stays open, the server still refuses what it refuses */ }
  if (token() && !session.identity) session.identity = { kind: 'teacher' };
  return session;
}

/** A student's name, given once: the server answers with the identity its cookie now holds. */
export async function join(name) {
  const body = await request('POST', '/api/session', { name });
  session.identity = body?.identity ?? body ?? null;
  if (body?.mode) session.mode = body.mode;
  return session.identity;
}

export function isTeacher() {
  return session.identity?.kind === 'teacher' || !!token();
}

/** Whether this browser may command, cancel or delete the run (the server decides anyway). */
export function mayChange(run) {
  if (session.mode === 'open') return true;
  if (isTeacher()) return true;
  if (session.mode !== 'students') return false;
  const me = session.identity?.kind === 'student' ? session.identity.id : null;
  return !!me && run?.owner?.id === me;
}

/** Why not, for a disabled button's tooltip. */
export function whyNot(run) {
  if (session.mode === 'token') return 'only the teacher (with the token) may change runs on this server';
  if (!session.identity) return 'type your name first (top right) to fly runs of your own';
  return run?.owner?.name ? `this run is ${run.owner.name}'s: only they (or the teacher) can command or change it; you may watch it`
    : 'this run is not yours: only its owner (or the teacher) can command or change it; you may watch it';
}

export function myId() {
  return session.identity?.kind === 'student' ? session.identity.id : null;
}
