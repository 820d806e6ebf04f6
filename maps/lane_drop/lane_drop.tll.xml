<?xml version="1.0" encoding="UTF-8"?>
<!-- The signal at Flow's node 3, where ALINEA meters the four lanes. Its static program is always green:
     without a controller the lane drop runs as if there were no signal (no control, NC). -->
<tlLogics>
    <tlLogic id="3" type="static" programID="0" offset="0">
        <phase duration="3600" state="GGGG"/>
    </tlLogic>
</tlLogics>
