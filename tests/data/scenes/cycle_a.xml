<scene version="3.0.0">
    <include filename="cycle_b.xml"/>
</scene>
