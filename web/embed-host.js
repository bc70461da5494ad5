// For the page that embeds EPike in an iframe (docs/embedding.md, "Embed"):
// each EPike frame on the page takes the height its page posts,
// {type: "epike:height", height} (CSS pixels), so it never scrolls inside.
// Include it as it is (<script src="embed-host.js"></script>) or paste it.
window.addEventListener("message", function (event) {
  var d = event.data;
  if (!d || d.type !== "epike:height" || !(d.height > 0 && d.height < 100000)) return;
  var frames = document.getElementsByTagName("iframe");
  for (var i = 0; i < frames.length; i++) {
    if (frames[i].contentWindow === event.source) frames[i].style.height = Math.ceil(d.height) + "px";
  }
});
