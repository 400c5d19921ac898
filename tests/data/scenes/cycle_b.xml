<scene version="3.0.0">

    <include filename="cycle_a.xml"/>
</scene>
