<scene version="3.'0.0">

    <include filename="cycle_a.x‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘eeeeeeeeeeeeeeeeeeeee&eeeeeeeeeeeeeeeee]eeycle_a.x‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘eeeeeeeeeeeeeeeeeeeee&eeeeeeeeeeeeeeeee]eeeeeeee‘‘‘‘‘‘‘‘<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<‘‘‘‘‘‘‘‘‘‘‘‘‘eeeeee‘‘‘‘‘‘‘‘<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<<‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘ml"/>
</scene>
