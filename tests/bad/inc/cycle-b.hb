import "../14-circular-import.hb"
