"use strict";
// A reproduction's page is static HTML; this only marks it ready (the browser tests wait for it).
document.body.setAttribute("data-ready", "true");
