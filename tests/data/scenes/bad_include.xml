<scene version="3.0.0">
    <default name="x" value="1"/>
    <include filename="missing/nowhere.xml"/>
</scene>
