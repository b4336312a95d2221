// The page's preferences kept in this browser (the sidebar hidden, presentation mode).
const kPrefsKey = 'octosim.prefs.v1';

export function loadPrefs() {
  try { return JSON.parse(localStorage.getItem(kPrefsKey) ?? '{}') ?? {}; } catch { return {}; }
}
export function savePrefs(p) {
  try { localStorage.setItem(kPrefsKey, JSON.stringify(p)); } catch { /* not kept */ }
}
