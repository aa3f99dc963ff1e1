// The console's token (dynamics_client run --ui-token-file) when the page was opened as
// /?token=TOKEN: passed on to the API and the WebSocket, which a browser cannot give an
// Authorization header. Without one the cookie set with the page (or no token) is used.
const token = new URLSearchParams(window.location.search).get('token');

export function withToken(url) {
  return token ? `${url}${url.includes('?') ? '&' : '?'}token=${encodeURIComponent(token)}` : url;
}
