// Asks for the volume's description as soon as the page starts, while its other scripts load:
// the first frame waits for it (viewer.js takes the answer from here).
'use strict';
window.hsoInfoRequest = fetch('/api/info', {
  headers: { 'X-HSO-Token': new URLSearchParams(location.search).get('token') || '' },
});
